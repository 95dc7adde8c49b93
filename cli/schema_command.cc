#include "cli/schema_command.h"

#include <array>

#include "cli/exit_codes.h"
#include "cli/option_field.h"
#include "control/plan_schema.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/task_schema.h"

namespace finemotion::cli {
namespace {

constexpr std::array kSchemas = {
    SchemaEntry{"plan", "plan files (finemotion.plan/1, docs/plan-file.md)",
                &control::PlanJsonSchema},
    SchemaEntry{"task", "task files (finemotion: 1, docs/task-file.md), as JSON",
                &io::TaskJsonSchema},
};

}  // namespace

std::span<const SchemaEntry> Schemas() { return kSchemas; }

std::string SchemaNames() {
  std::string names;
  for (const SchemaEntry& entry : kSchemas) {
    if (!names.empty()) names += ", ";
    names += entry.name;
  }
  return names;
}

int RunSchema(const SchemaOptions& options, std::ostream& out) {
  if (options.name.empty()) {
    throw io::InputError(OptionField("NAME"), "missing; choose " + SchemaNames());
  }
  const SchemaEntry* chosen = nullptr;
  for (const SchemaEntry& entry : kSchemas) {
    if (entry.name == options.name) chosen = &entry;
  }
  if (chosen == nullptr) {
    throw io::InputError(OptionField("NAME"),
                         "unknown schema '" + options.name + "'; choose " + SchemaNames());
  }
  const std::string text = chosen->text();
  if (options.output_path.empty()) {
    out << text << std::flush;
  } else {
    io::WriteFileAtomically(options.output_path, text);
  }
  return kExitOk;
}

}  // namespace finemotion::cli
