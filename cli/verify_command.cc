#include "cli/verify_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "cli/campaign_options.h"
#include "cli/exit_codes.h"
#include "cli/mpi_ranks.h"
#include "cli/option_field.h"
#include "cli/plan_command.h"
#include "cli/quantity_option.h"
#include "cli/task_arm.h"
#include "cli/task_option.h"
#include "cli/verify_zone_map.h"
#include "control/plan_file.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/task_loader.h"
#include "io/units.h"
#include "planner/strategy.h"
#include "sim/mujoco_plant.h"
#include "verify/campaign.h"
#include "verify/campaign_svg.h"
#include "verify/cross_validation.h"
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

// Everything a campaign needs, every input checked (io::InputError) before any trial runs.
struct PreparedCampaign {
  io::Task task;
  verify::CampaignOptions campaign;
  std::vector<verify::StrategyRun> runs;
};

PreparedCampaign Prepare(const VerifyOptions& options) {
  PreparedCampaign p;
  p.task = io::LoadTask(options.task_path);
  if (options.trials < 1 || options.trials > kMaxTrials) {
    throw io::InputError(
        OptionField("--trials"),
        std::to_string(options.trials) + " must be between 1 and " + std::to_string(kMaxTrials));
  }
  CheckThreadsOption(options.threads);
  verify::CampaignOptions& campaign = p.campaign;
  if (!options.shard.empty()) campaign.shard = ParseShard(options.shard, options.trials);
  campaign.trials = options.trials;
  campaign.seed = options.seed;
  campaign.threads = options.threads;
  campaign.model_error = ParseModelErrorOptions(options.mass_error, options.com_error);
  campaign.engine = ParseEngineOption(options.engine);
  campaign.arm = TaskArm(p.task, options.task_path);
  campaign.robot = RobotName(p.task);
  p.runs = ChooseRuns(p.task, options);
  for (const verify::StrategyRun& run : p.runs) control::ValidatePlanForTask(run.plan, p.task);
  return p;
}

// The JSON report to `output_path` and, with a task, the figure to `svg_path` (together,
// atomically; none when empty), then the report on `out`: the JSON with `json`, else the
// table. What verify and merge write alike.
void WriteReport(const verify::CampaignResult& result, const std::string& output_path,
                 const std::string& svg_path, const io::Task* task, bool json, std::ostream& out) {
  const std::string text = verify::CampaignReportJson(result);
  std::vector<io::FileContents> files;
  if (!output_path.empty()) files.push_back({output_path, text});
  if (!svg_path.empty() && task != nullptr) {
    files.push_back({svg_path, verify::CampaignSvg(result, *task)});
  }
  io::WriteFilesAtomically(files);
  out << (json ? text : verify::CampaignReportText(result)) << std::flush;
}

void WriteReport(const verify::CampaignResult& result, const VerifyOptions& options,
                 const io::Task* task, std::ostream& out) {
  WriteReport(result, options.output_path, options.svg_path, task, options.json, out);
}

// The campaign in this one process, with checkpoints and --resume.
int RunHere(const VerifyOptions& options, const PreparedCampaign& p, std::ostream& out) {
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
    const std::string why_not =
        verify::ResumeMismatch(*finished, p.campaign, p.runs, p.task.dimension);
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
  const verify::CampaignResult result = verify::RunCampaign(
      p.task, p.runs, p.campaign, TerminalProgress(options.progress, "", "trials"),
      options.task_path, checkpoint);
  WriteReport(result, options, &p.task, out);
  // The report is out: the checkpoint has served (a campaign without -o keeps it until its
  // report has been printed).
  if (!checkpoint_path.empty()) std::filesystem::remove(checkpoint_path);
  return kExitOk;
}

// What only a campaign over several ranks refuses. A checkpoint would hold one rank's piece,
// which depends on the rank count; shards (each a job that can resume) are the way to make a
// long campaign survive interruptions (docs/scaling.md).
void CheckRanks(const VerifyOptions& options, const verify::CampaignOptions& campaign, int ranks) {
  if (options.resume || !options.checkpoint_path.empty()) {
    throw io::InputError(OptionField("--resume, --checkpoint"),
                         "not available with " + std::to_string(ranks) +
                             " MPI ranks: run --shard K/N jobs instead, each of which can "
                             "resume (docs/scaling.md)");
  }
  // Every rank needs a trial: piece r of shard K/N is shard (K-1)P + r + 1 of N·P, and
  // each of those holds one when N·P <= T.
  const int count = campaign.shard.count;
  if (static_cast<long>(count) * ranks > campaign.trials) {
    const std::string most = std::to_string(campaign.trials / count);
    throw io::InputError(
        OptionField("mpirun -n"),
        std::to_string(ranks) + " ranks for " + std::to_string(campaign.trials) + " trials" +
            (count > 1 ? " in " + std::to_string(count) + " shards" : std::string()) +
            ": every rank needs a trial; use at most " + most + " ranks");
  }
}

// The campaign split over the ranks of an MPI launch: rank r runs piece r of the shard
// (verify::Shard::Piece), rank 0 gathers the pieces' reports, merges them into the shard's
// result (the very one a single process computes) and alone writes and prints it.
int RunOnRanks(const VerifyOptions& options, MpiRanks& ranks, std::ostream& out) {
  // Every rank checks the inputs (each may read its own copy of the files); all stop on the
  // first failure, which main() prints on rank 0 alone.
  std::optional<PreparedCampaign> p;
  RankFailure failure;
  try {
    p = Prepare(options);
    CheckRanks(options, p->campaign, ranks.size());
  } catch (const std::invalid_argument& e) {
    failure = {kExitBadInput, e.what()};
  } catch (const std::exception& e) {
    failure = {kExitInternal, e.what()};
  }
  failure = ranks.FirstFailure(failure);
  if (failure.exit_code == kExitBadInput) throw std::invalid_argument(failure.message);
  if (failure.exit_code != kExitOk) throw std::runtime_error(failure.message);

  const auto start = std::chrono::steady_clock::now();
  verify::CampaignOptions piece = p->campaign;
  piece.shard = p->campaign.shard.Piece(ranks.rank(), ranks.size());
  // Rank 0's own rate: the ranks run alike, so it stands for each.
  const verify::CampaignProgress progress =
      ranks.rank() == 0
          ? TerminalProgress(options.progress, "rank 0 of " + std::to_string(ranks.size()) + ": ",
                             "trials")
          : verify::CampaignProgress();
  std::vector<std::string> reports;
  try {
    const verify::CampaignResult mine =
        verify::RunCampaign(p->task, p->runs, piece, progress, options.task_path);
    reports = ranks.GatherToRoot(verify::CampaignReportJson(mine));
  } catch (const std::exception& e) {
    // The other ranks wait for this one in GatherToRoot: end them all.
    std::fprintf(stderr,
                 "finemotion: internal error on rank %d of %d: %s (please report it with the "
                 "command and the task file)\n",
                 ranks.rank(), ranks.size(), e.what());
    ranks.Abort(kExitInternal);
  }
  if (ranks.rank() != 0) return kExitOk;
  std::vector<verify::CampaignResult> pieces;
  std::vector<std::string> names;
  verify::CampaignResult result;
  try {
    for (std::size_t r = 0; r < reports.size(); ++r) {
      names.push_back("rank " + std::to_string(r));
      pieces.push_back(verify::ReadCampaignReport(reports[r], names.back()));
    }
    result = verify::MergeCampaigns(pieces, names, p->campaign.shard);
  } catch (const std::invalid_argument& e) {
    // The ranks' own reports that do not merge are a bug, not bad input.
    throw std::logic_error(std::string("the ranks' pieces do not merge: ") + e.what());
  }
  result.options = p->campaign;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteReport(result, options, &p->task, out);
  return kExitOk;
}

// "0.1 mm, 0.5 mm, 1 mm": radial clearances, each as --clearance takes one.
std::vector<double> ParseClearances(const std::string& text) {
  const std::vector<double> clearances =
      ParseQuantityList("--clearances", text, io::Quantity::kLength);
  for (const double c : clearances) CheckClearance("--clearances", text, c);
  return clearances;
}

// --engine both: the campaign on both engines in the same worlds, per clearance, and the
// agreement table (verify/cross_validation.h).
int RunCrossValidate(const VerifyOptions& options, std::ostream& out) {
  ParseEngineOption("mujoco");  // the one-line refusal in a build without MuJoCo
  if (!options.shard.empty() || options.resume || !options.checkpoint_path.empty() ||
      !options.svg_path.empty()) {
    throw io::InputError(OptionField("--engine both"),
                         "runs whole campaigns in one process: no --shard, --resume, "
                         "--checkpoint or --svg");
  }
  VerifyOptions native = options;
  native.engine = "native";  // the campaign options; RunCrossValidation sets each engine
  PreparedCampaign p = Prepare(native);
  if (p.task.kind != io::TaskKind::kPegInHole) {
    throw io::InputError(OptionField("--engine both"),
                         "cross-validates peg_in_hole tasks (a clearance to vary)");
  }
  std::vector<double> clearances = {p.task.hole->radius - p.task.peg.radius};
  if (!options.clearances.empty()) {
    if (!options.plan_path.empty()) {
      throw io::InputError(OptionField("--clearances"),
                           "re-plans at each clearance: give --strategy, not --plan");
    }
    clearances = ParseClearances(options.clearances);
  }
  const verify::PlanFor plan_for = [&](const io::Task& variant) {
    if (!options.plan_path.empty()) return p.runs;
    std::vector<verify::StrategyRun> runs = ChooseRuns(variant, options);
    for (const verify::StrategyRun& run : runs) control::ValidatePlanForTask(run.plan, variant);
    return runs;
  };
  const verify::CrossProgress progress = [&](const std::string& label) {
    return TerminalProgress(options.progress, label, "trials");
  };
  const verify::CrossValidation result = verify::RunCrossValidation(
      p.task, clearances, plan_for, p.campaign, options.task_path, progress);
  const std::string json = verify::CrossValidationJson(result);
  if (!options.output_path.empty()) io::WriteFileAtomically(options.output_path, json);
  out << (options.json ? json : verify::CrossValidationText(result)) << std::flush;
  return kExitOk;
}

}  // namespace

int RunVerify(const VerifyOptions& options, std::ostream& out) {
  MpiRanks ranks;  // one rank unless an MPI launcher started this process
  if (options.engine == "both") {
    if (ranks.size() > 1) {
      throw io::InputError(OptionField("--engine both"), "runs in one process");
    }
    if (options.zone_map.enabled) {
      throw io::InputError(OptionField("--engine both"), "does not measure a zone map");
    }
    return RunCrossValidate(options, out);
  }
  if (!options.clearances.empty()) {
    throw io::InputError(OptionField("--clearances"), "needs --engine both");
  }
  if (options.zone_map.enabled) {
    if (options.engine != "native") {
      throw io::InputError(OptionField("--engine"), "the measured zone map runs the native engine");
    }
    if (ranks.size() > 1) {
      throw io::InputError(OptionField("--zone-map"),
                           "runs in one process (its cells run in turn, each on --threads)");
    }
    return RunVerifyZoneMap(options, out);
  }
  if (ranks.size() > 1) return RunOnRanks(options, ranks, out);
  return RunHere(options, Prepare(options), out);
}

int RunMerge(const MergeOptions& options, std::ostream& out) {
  if (options.inputs.empty()) {
    throw io::InputError(OptionField("REPORT"), "give the shard reports to merge");
  }
  std::vector<verify::CampaignResult> parts;
  for (const std::string& path : options.inputs) {
    parts.push_back(verify::ReadCampaignReport(ReadText(path), path));
  }
  WriteReport(verify::MergeCampaigns(parts, options.inputs), options.output_path, "", nullptr,
              options.json, out);
  return kExitOk;
}

}  // namespace finemotion::cli
