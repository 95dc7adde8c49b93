#include "cli/simulate_command.h"

#include <cmath>
#include <optional>
#include <vector>

#include "cli/campaign_options.h"
#include "cli/exit_codes.h"
#include "cli/option_field.h"
#include "cli/pose_option.h"
#include "cli/quantity_option.h"
#include "cli/task_arm.h"
#include "cli/task_option.h"
#include "control/plan_file.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/task_loader.h"
#include "io/units.h"
#include "sim/rollout.h"
#include "sim/rollout_report.h"

namespace finemotion::cli {
namespace {

// Bounds that catch typos, far beyond any model a controller would run with: a mass off by
// a factor of ten, a centre of mass a metre away.
constexpr double kMaxMassScale = 10;
constexpr double kMaxComOffset = 1;  // m

double ParseMassScale(const std::string& text) {
  double scale = 0;
  try {
    scale = io::ParseQuantity(text, io::Quantity::kDimensionless);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(OptionField("--estimate-mass"), "'" + text + "': " + e.what());
  }
  if (!(scale > 0 && scale <= kMaxMassScale)) {
    throw io::InputError(OptionField("--estimate-mass"),
                         "'" + text + "' must be a factor in (0, 10]");
  }
  return scale;
}

Eigen::Vector3d ParseComOffset(const std::string& text) {
  std::vector<std::string> items;
  try {
    items = io::SplitQuantityList(text);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(OptionField("--estimate-com"), "'" + text + "': " + e.what());
  }
  if (items.size() != 3) {
    throw io::InputError(OptionField("--estimate-com"),
                         "'" + text + "' must be \"x y z\" (3 lengths, in the peg frame)");
  }
  Eigen::Vector3d c;
  for (int k = 0; k < 3; ++k) {
    try {
      c(k) = io::ParseQuantity(items[k], io::Quantity::kLength);
    } catch (const std::invalid_argument& e) {
      throw io::InputError(OptionField("--estimate-com"), "'" + items[k] + "': " + e.what());
    }
  }
  if (!(c.norm() <= kMaxComOffset)) {
    throw io::InputError(OptionField("--estimate-com"), "'" + text + "' must be within 1 m");
  }
  return c;
}

}  // namespace

int RunSimulate(const SimulateOptions& options, std::ostream& out) {
  const io::Task task = LoadTaskWithClearance(options.task_path, options.clearance);
  if (options.plan_path.empty()) throw io::InputError(OptionField("--plan"), "a plan is required");
  const control::Plan plan = control::ReadPlan(options.plan_path);
  control::ValidatePlanForTask(plan, task);
  const sim::Engine engine = ParseEngineOption(options.engine);
  std::vector<double> offset(task.dimension == 2 ? 3 : 6, 0.0);
  if (!options.offset.empty()) {
    offset = ParsePoseOption(options.offset, task.dimension, "--offset");
  }
  sim::RolloutOptions rollout;
  rollout.engine = engine;
  rollout.X_NT = PoseToIsometry(offset);
  rollout.seed = options.seed;
  if (!options.mu.empty()) rollout.mu = ParseMuOption(options.mu);
  if (!options.estimate_mass.empty()) {
    rollout.estimate_mass_scale = ParseMassScale(options.estimate_mass);
  }
  if (!options.estimate_com.empty())
    rollout.estimate_com_offset = ParseComOffset(options.estimate_com);
  rollout.record_trace = !options.trace_path.empty() || !options.svg_path.empty();
  rollout.arm = TaskArm(task, options.task_path);  // on either engine

  sim::RolloutReport report;
  report.task_source = TaskSource(options.task_path, options.clearance, task);
  report.plan_source = options.plan_path;
  report.engine = options.engine;
  report.robot = RobotName(task);
  report.offset = offset;
  report.X_NT = rollout.X_NT;
  report.seed = options.seed;
  report.mu = rollout.mu.value_or(0.5 * (task.friction.low + task.friction.high));
  report.estimate_mass_scale = rollout.estimate_mass_scale;
  report.estimate_com_offset = rollout.estimate_com_offset;
  report.dimension = task.dimension;
  report.result = sim::RunRollout(task, plan, rollout);

  const std::string text =
      options.json ? sim::RolloutJson(report, plan) : sim::RolloutText(report, plan);
  std::vector<io::FileContents> files;
  if (!options.output_path.empty()) files.push_back({options.output_path, text});
  if (!options.trace_path.empty()) {
    files.push_back({options.trace_path, sim::RolloutTraceCsv(report, plan)});
  }
  if (!options.svg_path.empty()) {
    files.push_back({options.svg_path, sim::RolloutSvg(report, task)});
  }
  io::WriteFilesAtomically(files);
  if (options.output_path.empty()) out << text << std::flush;
  return report.result.success ? kExitOk : kExitInfeasible;
}

}  // namespace finemotion::cli
