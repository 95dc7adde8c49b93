#pragma once
// Reads and validates task files (YAML, `finemotion: 1`). See docs/task-file.md.

#include <filesystem>
#include <string_view>

#include "io/task.h"

namespace finemotion::io {

// The task file format version this build reads.
inline constexpr int kTaskFormatVersion = 1;

// Reads the task file at `path`. Throws InputError naming file, line, field, value and rule
// for every rule a task breaks (unknown key, missing field, bad unit, peg not narrower than
// hole, ...), and for a file that cannot be read or is not YAML.
Task LoadTask(const std::filesystem::path& path);

// The same for YAML text already in memory; `source_name` stands in for the file name.
Task ParseTask(std::string_view yaml_text, std::string_view source_name);

}  // namespace finemotion::io
