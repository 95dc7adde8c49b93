#pragma once
// `finemotion schema NAME`: prints the published JSON Schema of one of finemotion's file
// formats (DESIGN.md "The plan file"), for validating files with any draft 2020-12
// validator (docs/plan-file.md "Schema").

#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace finemotion::cli {

struct SchemaOptions {
  std::string name;         // NAME: one of SchemaNames(); empty when not given
  std::string output_path;  // -o: the schema goes to this file instead of stdout
};

// One schema `finemotion schema` knows.
struct SchemaEntry {
  std::string_view name;   // the NAME that selects it
  std::string_view about;  // what it describes, for --help
  std::string (*text)();   // the schema as JSON text
};

// Every schema, in the order --help lists them: the one table NAME is checked against.
std::span<const SchemaEntry> Schemas();

// The names of Schemas(), comma-separated ("plan"), for messages and --help.
std::string SchemaNames();

// Prints (or with -o writes atomically) the schema named options.name. Throws io::InputError
// naming NAME and listing the names for a missing or unknown name, io::OutputError when the
// file cannot be written. Returns the exit code.
int RunSchema(const SchemaOptions& options, std::ostream& out);

}  // namespace finemotion::cli
