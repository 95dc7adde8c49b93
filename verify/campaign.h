#pragma once
// A Monte Carlo campaign (issue 7): every strategy's plan run in the same N sampled worlds
// (paired trials), in parallel. Trial i's world comes from (seed, i) alone
// (verify/world_sampler.h), outcomes are stored by trial index, and every statistic is
// computed from them in trial order afterwards, so the outcomes, and the report built from
// them, are the same bytes for any thread count.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "control/plan.h"
#include "io/task.h"
#include "sim/arm_mount.h"
#include "verify/world_sampler.h"

namespace finemotion::verify {

// The K-th (1-based) of N equal parts of a campaign: trials [⌊(K−1)T/N⌋, ⌊KT/N⌋). Every
// trial's world is that of the whole campaign, so the parts merge into the whole.
struct Shard {
  int index = 1;
  int count = 1;
  long Begin(long trials) const { return static_cast<long>((index - 1) * trials / count); }
  long End(long trials) const { return static_cast<long>(index * trials / count); }
  // The `part`-th (0-based) of `parts` pieces of this shard: shard (K−1)·P + part + 1 of N·P.
  // The pieces partition the shard's trials in order, since ⌊((K−1)P + r)T/(NP)⌋ is
  // ⌊(K−1)T/N⌋ at r = 0 and ⌊KT/N⌋ at r = P. How `mpirun -n P finemotion verify --shard
  // K/N` gives each rank its trials (docs/scaling.md); a piece holds a trial when N·P <= T.
  Shard Piece(int part, int parts) const { return {(index - 1) * parts + part + 1, count * parts}; }
};

struct CampaignOptions {
  long trials = 1000;  // of the whole campaign
  std::uint64_t seed = 1;
  int threads = 0;  // 0: every core
  ModelError model_error;
  Shard shard;                                // the part this run does
  sim::Engine engine = sim::Engine::kNative;  // the physics every trial runs on
  // What holds the peg: "free" (the peg alone), or the arm the task names (its name or URDF
  // path) with its mount (sim/arm_mount.h), which every trial runs, on either engine.
  std::string robot = "free";
  std::optional<sim::ArmMount> arm;
};

// What a campaign keeps of one rollout.
struct TrialOutcome {
  std::uint64_t trial = 0;
  bool success = false;
  control::FailureReason reason = control::FailureReason::kNone;
  double time = 0;         // s, to success or failure
  double max_force = 0;    // N, the largest contact force
  double final_depth = 0;  // m, below the true mouth
  // Per phase of the plan (index as in plan.phases): time spent in it (s; 0 if not visited)
  // and whether it was visited.
  std::vector<double> phase_time;
  std::vector<bool> phase_visited;
};

struct StrategyRun {
  std::string strategy;  // the plan's strategy name (or the plan file's)
  std::string source;    // where the plan came from: "planned" or a file path
  control::Plan plan;
};

struct StrategyOutcomes {
  std::string strategy;
  std::string plan_source;               // "planned" or the plan file's path
  std::vector<std::string> phase_names;  // the plan's phases, in order
  std::vector<TrialOutcome> trials;      // trials first_trial, first_trial + 1, …
};

struct CampaignResult {
  CampaignOptions options;
  std::string task_source;                   // the task file's path as given
  int dimension = 2;                         // the task's
  long first_trial = 0;                      // the shard's first trial
  std::vector<SampledWorld> worlds;          // trials first_trial, first_trial + 1, …
  std::vector<StrategyOutcomes> strategies;  // in the order given
  double wall_seconds = 0;                   // timing: not part of the deterministic report
};

// Called from the calling thread (never concurrently) with the trials finished so far.
using CampaignProgress = std::function<void(long done, long total)>;

// Checkpoints of a long campaign: `write` gets the campaign's finished trials (a result whose
// worlds and outcomes are the first trials of the shard) after a batch, at most once per
// `interval_s`, from the calling thread. `resume` is such a result read back
// (verify/report_merge.h): its trials are taken as they are and the campaign goes on after
// them, so an interrupted campaign resumed gives the report an uninterrupted one gives.
struct CampaignCheckpoint {
  std::function<void(const CampaignResult& finished)> write;
  double interval_s = 5;
  const CampaignResult* resume = nullptr;
};

// Why `finished` cannot resume the campaign of `options` and `strategies` (another seed,
// trial count, shard, model error, set of strategies or phases, or more trials than the
// shard has); empty when it can.
std::string ResumeMismatch(const CampaignResult& finished, const CampaignOptions& options,
                           const std::vector<StrategyRun>& strategies, int dimension);

// Runs every strategy in every world of the shard. Throws std::invalid_argument for bad
// options (a shard outside 1..count) and
// io::InputError / std::invalid_argument for a plan that does not fit the task (checked
// before any trial runs).
CampaignResult RunCampaign(const io::Task& task, const std::vector<StrategyRun>& strategies,
                           const CampaignOptions& options, const CampaignProgress& progress = {},
                           const std::string& task_source = "",
                           const CampaignCheckpoint& checkpoint = {});

}  // namespace finemotion::verify
