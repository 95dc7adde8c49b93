#pragma once
// Plan files: JSON, "format": "finemotion.plan/1" (docs/plan-file.md describes every field).
// Reading validates everything a plan can get wrong on its own; ValidatePlanForTask checks
// that it was made for the task a run uses. Every error is an io::InputError naming the
// file, the field path (e.g. "phases[2].guards[0].next"), the value and the rule.

#include <string>
#include <string_view>

#include "control/plan.h"
#include "io/task.h"

namespace finemotion::control {

// Reads and validates the plan file at `path`. Throws io::InputError for a file that cannot
// be read, malformed JSON (with its line and byte), and every rule ParsePlan checks.
Plan ReadPlan(const std::string& path);

// The same for JSON text in memory; `source` stands in for the file name in messages and
// becomes nothing else. Rejects: a wrong or missing "format", unknown keys, missing required
// fields, wrong types, non-finite numbers, and every rule of ValidatePlan.
Plan ParsePlan(std::string_view json_text, const std::string& source);

// Checks a plan built in memory (e.g. by planner/) as ParsePlan checks a file: no phases,
// duplicate or reserved phase names, a guard naming an unknown phase, a failure guard
// without a reason (or a reason on another guard), a non-unit guard axis, a negative dwell
// or timeout, an unknown contact state, σ not 0/1, a rotation that is not orthonormal,
// non-finite numbers, non-positive limits or rate, a certificate that is not JSON, a task
// digest that does not hold together, and every rule of ValidateTaskSpecification (planar
// when the digest's dimension is 2), the message prefixed with the phase's field path.
// Throws io::InputError whose file is `source`.
void ValidatePlan(const Plan& plan, const std::string& source);

// The plan as JSON text (two-space indentation, vectors and rotations on one line, final
// newline), numbers in shortest round-trip form, so that
// WritePlanJson(ParsePlan(WritePlanJson(p))) == WritePlanJson(p). Every field is written,
// defaults included, except those a kind does not take. Demands finite numbers (FM_DEMAND);
// meant for plans ValidatePlan accepts.
std::string WritePlanJson(const Plan& plan);

// Checks that `plan` was made for `task`: kind and dimension equal, peg shape equal and
// radius, length, mass within a relative 1e-9, hole shape, radius, depth, chamfer and chamfer
// angle (or the base's radius and depth) likewise. Friction is not compared: a plan may be
// robust over a range. Throws io::InputError naming the plan's field (e.g. "task.peg.radius_m"),
// both values and the task file.
void ValidatePlanForTask(const Plan& plan, const io::Task& task);

}  // namespace finemotion::control
