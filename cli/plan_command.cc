#include "cli/plan_command.h"

#include <vector>

#include "cli/exit_codes.h"
#include "cli/option_field.h"
#include "cli/task_arm.h"
#include "cli/task_option.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/task_loader.h"
#include "planner/plan_report.h"
#include "planner/strategy.h"

namespace finemotion::cli {

std::string StrategyHelp() {
  std::string text = "  auto                the entry analysis's choice (default)\n";
  for (const planner::StrategyInfo& s : planner::Strategies()) {
    std::string name(s.name);
    name.resize(20, ' ');
    text += "  " + name + std::string(s.description) + "\n";
  }
  return text;
}

void CheckStrategyName(const std::string& name, const std::string& extra) {
  bool known = name == "auto" || (!extra.empty() && name == extra);
  std::string names = "auto";
  if (!extra.empty()) names += ", " + extra;
  for (const planner::StrategyInfo& s : planner::Strategies()) {
    known = known || s.name == name;
    names += ", " + std::string(s.name);
  }
  if (!known) {
    throw io::InputError(OptionField("--strategy"),
                         "'" + name + "' is not a strategy; choose " + names);
  }
}

int RunPlan(const PlanOptions& options, std::ostream& out) {
  const io::Task task = LoadTaskWithClearance(options.task_path, options.clearance);
  CheckStrategyName(options.strategy);
  planner::PlanOptions plan_options;
  plan_options.strategy = options.strategy;
  plan_options.allow_search = !options.no_search;
  const planner::PlanResult result = planner::PlanTask(task, plan_options);
  if (result.status == planner::PlanStatus::kInvalidTask) {
    throw io::InputError(OptionField("--strategy"), "'" + options.strategy + "': " + result.reason);
  }
  const std::string source = TaskSource(options.task_path, options.clearance, task);
  const std::vector<std::string> warnings = ArmWarnings(task, options.task_path);
  const std::string report = options.json ? planner::PlanReportJson(result, source, warnings)
                                          : planner::PlanReportText(result, source, warnings);
  std::vector<io::FileContents> files;
  if (!options.output_path.empty() && result.status == planner::PlanStatus::kPlanned) {
    files.push_back({options.output_path, planner::PlanFileJson(result)});
  }
  if (!options.report_path.empty()) files.push_back({options.report_path, report});
  io::WriteFilesAtomically(files);
  if (options.report_path.empty()) out << report << std::flush;
  return result.status == planner::PlanStatus::kPlanned ? kExitOk : kExitInfeasible;
}

}  // namespace finemotion::cli
