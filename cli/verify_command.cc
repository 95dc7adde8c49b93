#include "cli/verify_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "cli/campaign_options.h"
#include "cli/exit_codes.h"
#include "cli/option_field.h"
#include "cli/plan_command.h"
#include "cli/verify_zone_map.h"
#include "control/plan_file.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/task_loader.h"
#include "io/units.h"
#include "planner/strategy.h"
#include "verify/campaign.h"
#include "verify/campaign_svg.h"
#include "verify/report_merge.h"
#include "verify/verify_report.h"

namespace finemotion::cli {
namespace {

// Far beyond any campaign a machine finishes: a typo (an extra digit or two) rather than a plan.
constexpr long kMaxTrials = 100'000'000;

verify::StrategyRun Planned(const io::Task& task, const std::string& name) {
  planner::PlanOptions plan_options;
  plan_options.strategy = name;
  const planner::PlanResult result = planner::PlanTask(task, plan_options);
  if (result.status != planner::PlanStatus::kPlanned) {
    throw io::InputError(OptionField("--strategy"),
                         "'" + name + "' has no plan for this task: " + result.reason);
  }
  return {result.strategy, "planned", result.plan};
}

std::vector<verify::StrategyRun> ChooseRuns(const io::Task& task, const VerifyOptions& options) {
  if (!options.plan_path.empty()) {
    if (options.strategy != "auto") {
      throw io::InputError(OptionField("--strategy"), "give --plan or --strategy, not both");
    }
    control::Plan plan = control::ReadPlan(options.plan_path);
    return {{plan.strategy.empty() ? std::string("plan") : plan.strategy, options.plan_path,
             std::move(plan)}};
  }
  std::vector<verify::StrategyRun> runs;
  if (options.strategy == "all") {
    // The planned strategy, then every baseline that plans for this task, in the order
    // `finemotion plan --help` lists them.
    runs.push_back(Planned(task, "auto"));
    for (const planner::StrategyInfo& s : planner::Strategies()) {
      if (!s.baseline) continue;
      planner::PlanOptions plan_options;
      plan_options.strategy = std::string(s.name);
      const planner::PlanResult result = planner::PlanTask(task, plan_options);
      if (result.status == planner::PlanStatus::kPlanned) {
        runs.push_back({result.strategy, "planned", result.plan});
      }
    }
  } else {
    CheckStrategyName(options.strategy, "all");
    runs.push_back(Planned(task, options.strategy));
  }
  return runs;
}

// The whole file, or io::InputError naming it.
std::string ReadText(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    io::InputLocation where;
    where.file = path;
    throw io::InputError(where, "cannot be read");
  }
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// "K/N" with 1 <= K <= N <= trials.
verify::Shard ParseShard(const std::string& text, long trials) {
  verify::Shard shard;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> shard.index >> slash >> shard.count) || slash != '/' || !(in >> std::ws).eof()) {
    throw io::InputError(OptionField("--shard"), "'" + text + "' must be K/N, e.g. 2/8");
  }
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw io::InputError(OptionField("--shard"), "'" + text + "' must have 1 <= K <= N");
  }
  if (shard.count > trials) {
    throw io::InputError(OptionField("--shard"), "'" + text + "': more shards than the " +
                                                     std::to_string(trials) + " trials");
  }
  return shard;
}

}  // namespace

int RunVerify(const VerifyOptions& options, std::ostream& out) {
  if (options.zone_map.enabled) return RunVerifyZoneMap(options, out);
  const io::Task task = io::LoadTask(options.task_path);
  if (options.trials < 1 || options.trials > kMaxTrials) {
    throw io::InputError(
        OptionField("--trials"),
        std::to_string(options.trials) + " must be between 1 and " + std::to_string(kMaxTrials));
  }
  CheckThreadsOption(options.threads);
  verify::CampaignOptions campaign;
  if (!options.shard.empty()) campaign.shard = ParseShard(options.shard, options.trials);
  campaign.trials = options.trials;
  campaign.seed = options.seed;
  campaign.threads = options.threads;
  campaign.model_error = ParseModelErrorOptions(options.mass_error, options.com_error);
  const std::vector<verify::StrategyRun> runs = ChooseRuns(task, options);
  for (const verify::StrategyRun& run : runs) control::ValidatePlanForTask(run.plan, task);

  // A progress line on a terminal only: a log file or a pipe gets the report alone.
  const bool show = options.progress && isatty(fileno(stderr)) != 0;
  const auto start = std::chrono::steady_clock::now();
  verify::CampaignProgress progress;
  if (show) {
    progress = [&](long done, long total) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = elapsed > 0 ? done / elapsed : 0;
      const double eta = rate > 0 ? (total - done) / rate : 0;
      std::fprintf(stderr, "\r  %ld / %ld trials  %.0f /s  ETA %.0f s   ", done, total, rate, eta);
      if (done == total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  }
  // Checkpoints go next to the report unless a file is named; none without either.
  const std::string checkpoint_path =
      !options.checkpoint_path.empty()
          ? options.checkpoint_path
          : (options.output_path.empty() ? std::string() : options.output_path + ".checkpoint");
  if (options.resume && checkpoint_path.empty()) {
    throw io::InputError(OptionField("--resume"), "needs --checkpoint FILE or -o FILE");
  }
  if (!(options.checkpoint_interval > 0 && std::isfinite(options.checkpoint_interval))) {
    throw io::InputError(OptionField("--checkpoint-every"), "must be a positive number of seconds");
  }
  verify::CampaignCheckpoint checkpoint;
  checkpoint.interval_s = options.checkpoint_interval;
  std::optional<verify::CampaignResult> finished;
  if (options.resume && std::filesystem::exists(checkpoint_path)) {
    finished = verify::ReadCampaignReport(ReadText(checkpoint_path), checkpoint_path);
    const std::string why_not = verify::ResumeMismatch(*finished, campaign, runs, task.dimension);
    if (!why_not.empty()) {
      io::InputLocation where;
      where.file = checkpoint_path;
      throw io::InputError(where, "cannot resume this campaign: " + why_not);
    }
    checkpoint.resume = &*finished;
  }
  if (!checkpoint_path.empty()) {
    checkpoint.write = [&](const verify::CampaignResult& done) {
      io::WriteFileAtomically(checkpoint_path, verify::CampaignReportJson(done));
    };
  }
  const verify::CampaignResult result =
      verify::RunCampaign(task, runs, campaign, progress, options.task_path, checkpoint);
  const std::string json = verify::CampaignReportJson(result);
  std::vector<io::FileContents> files;
  if (!options.output_path.empty()) files.push_back({options.output_path, json});
  if (!options.svg_path.empty()) {
    files.push_back({options.svg_path, verify::CampaignSvg(result, task)});
  }
  io::WriteFilesAtomically(files);
  out << (options.json ? json : verify::CampaignReportText(result)) << std::flush;
  // The report is out: the checkpoint has served (a campaign without -o keeps it until its
  // report has been printed).
  if (!checkpoint_path.empty()) std::filesystem::remove(checkpoint_path);
  return kExitOk;
}

int RunMerge(const MergeOptions& options, std::ostream& out) {
  if (options.inputs.empty()) {
    throw io::InputError(OptionField("REPORT"), "give the shard reports to merge");
  }
  std::vector<verify::CampaignResult> parts;
  for (const std::string& path : options.inputs) {
    parts.push_back(verify::ReadCampaignReport(ReadText(path), path));
  }
  const verify::CampaignResult merged = verify::MergeCampaigns(parts, options.inputs);
  const std::string json = verify::CampaignReportJson(merged);
  if (!options.output_path.empty()) {
    const std::vector<io::FileContents> files = {{options.output_path, json}};
    io::WriteFilesAtomically(files);
  }
  out << (options.json ? json : verify::CampaignReportText(merged)) << std::flush;
  return kExitOk;
}

}  // namespace finemotion::cli
