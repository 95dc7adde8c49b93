#include "cli/verify_zone_map.h"

#include <string>
#include <vector>

#include "cli/campaign_options.h"
#include "cli/exit_codes.h"
#include "cli/option_field.h"
#include "cli/quantity_option.h"
#include "cli/task_arm.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/task_loader.h"
#include "verify/zone_map_campaign.h"
#include "verify/zone_map_campaign_report.h"

namespace finemotion::cli {
namespace {

// A grid beyond this is hours of trials at any M: a typo rather than a plan. (The analytic
// map takes up to 4096; each measured cell costs M rollouts.)
constexpr int kMaxGrid = 64;
constexpr long kMaxTrialsPerCell = 100'000;

// The options of a single campaign have no meaning for the sweep: refuse them rather than
// ignore them.
void RefuseCampaignOptions(const VerifyOptions& options) {
  const auto refuse = [](const char* option) {
    throw io::InputError(OptionField("--zone-map"),
                         std::string("cannot be combined with ") + option +
                             " (each cell plans the one-point strategy and runs its own trials)");
  };
  if (!options.plan_path.empty()) refuse("--plan");
  if (options.strategy != "auto") refuse("--strategy");
  if (!options.shard.empty()) refuse("--shard");
  if (!options.checkpoint_path.empty()) refuse("--checkpoint");
  if (options.resume) refuse("--resume");
}

}  // namespace

int RunVerifyZoneMap(const VerifyOptions& options, std::ostream& out) {
  RefuseCampaignOptions(options);
  const io::Task task = io::LoadTask(options.task_path);
  // The zone map is the object's (the paper's Figure 3): the analytic zones know no arm.
  if (task.robot.model != "free") {
    throw io::InputError(OptionField("--zone-map"),
                         "measures the zones of the free object; the task names a robot (" +
                             RobotName(task) + "): remove its robot: line");
  }
  const ZoneMapVerifyOptions& z = options.zone_map;
  if (z.grid < 2 || z.grid > kMaxGrid) {
    throw io::InputError(OptionField("--grid"), std::to_string(z.grid) + " must be between 2 and " +
                                                    std::to_string(kMaxGrid) + " cells per axis");
  }
  if (z.trials_per_cell < 1 || z.trials_per_cell > kMaxTrialsPerCell) {
    throw io::InputError(OptionField("--trials-per-cell"), std::to_string(z.trials_per_cell) +
                                                               " must be between 1 and " +
                                                               std::to_string(kMaxTrialsPerCell));
  }
  CheckThreadsOption(options.threads);
  verify::ZoneMapCampaignOptions sweep;
  sweep.grid = z.grid;
  sweep.trials_per_cell = static_cast<int>(z.trials_per_cell);
  if (!z.theta_unc.empty()) sweep.theta_unc = ParseThetaUncList("--theta-unc", z.theta_unc);
  sweep.seed = options.seed;
  sweep.threads = options.threads;
  sweep.model_error = ParseModelErrorOptions(options.mass_error, options.com_error);
  if (task.kind != io::TaskKind::kPegInHole || task.dimension != 2) {
    io::InputLocation where = OptionField("task");
    where.file = task.source;
    throw io::InputError(where,
                         "--zone-map measures the entry zones of planar peg_in_hole tasks; "
                         "this is a " +
                             std::to_string(task.dimension) + "D " +
                             std::string(io::ToString(task.kind)) + " task");
  }

  const verify::ZoneMapProgress progress = TerminalProgress(options.progress, "", "cells");
  verify::ZoneMapCampaignResult result;
  try {
    result = verify::RunZoneMapCampaign(task, sweep, progress, options.task_path);
  } catch (const std::invalid_argument& e) {
    // Only the map's spec is left to refuse here (a θ_u outside [0, 90°)).
    throw io::InputError(OptionField("--zone-map"), e.what());
  }
  const std::string json = verify::ZoneMapCampaignJson(result);
  std::vector<io::FileContents> files;
  if (!options.output_path.empty()) files.push_back({options.output_path, json});
  if (!options.svg_path.empty()) {
    files.push_back({options.svg_path, verify::ZoneMapCampaignSvg(result)});
  }
  io::WriteFilesAtomically(files);
  out << (options.json ? json : verify::ZoneMapCampaignText(result)) << std::flush;
  return kExitOk;
}

}  // namespace finemotion::cli
