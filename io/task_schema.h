#pragma once
// A JSON Schema (draft 2020-12) of the task file (docs/task-file.md), for editors and for
// tools that check a task before handing it over. It describes the YAML file as a YAML-to-JSON
// converter sees it: every section and key, which are required, the names a key takes, and
// each quantity as a number (SI) or a string "NUMBER UNIT" in one of that quantity's units.
//
// The schema is a necessary condition, never a stricter one: every file io::LoadTask accepts
// validates. It cannot say everything the loader checks: rules between values (a hole wider
// than its peg, success.depth within hole.depth), the sign or range of a value written with a
// unit, and whether a URDF file exists are left to the loader.

#include <string>

namespace finemotion::io {

// The schema as pretty-printed JSON text ending in a newline. The units are generated from
// the unit table of io/units.cc and the names from the loader's lists, so they cannot drift.
std::string TaskJsonSchema();

}  // namespace finemotion::io
