#pragma once
// The published JSON Schema of plan files (finemotion.plan/1; DESIGN.md "The plan file",
// docs/plan-file.md "Schema"): what `finemotion schema plan` prints, so that a robot driver
// written in another language can check a plan with any draft 2020-12 validator before it
// reads one.
//
// The schema encodes what JSON Schema can say about a plan: every key and its type, the
// required keys, no unknown keys, kinds as enums with exactly their own keys, vectors and
// rotations by shape, signs and ranges, the failure reasons and contact-state names. The
// rules it cannot say stay ReadPlan's (control/plan_file.h) and are listed in its
// description: orthonormal rotations, unit axes, phase names unique and named by guards,
// the planar rules, friction.low <= high, success depth within the hole, whole-number
// literals, finite numbers and duplicate keys. A plan the schema rejects is one ReadPlan
// rejects; tests/control/plan_schema_test.cc holds the two to that.

#include <string>

namespace finemotion::control {

// The schema's "$id".
inline constexpr const char* kPlanSchemaId = "https://finemotion.dev/schemas/plan-1.json";

// The JSON Schema (draft 2020-12) of plan files as JSON text: two-space indentation, final
// newline. The enums of names (kinds, shapes, failure reasons, contact states) and the
// defaults come from the code that reads plans, so the schema cannot drift from it.
std::string PlanJsonSchema();

}  // namespace finemotion::control
