#pragma once
// A Monte Carlo campaign (issue 7): every strategy's plan run in the same N sampled worlds
// (paired trials), in parallel. Trial i's world comes from (seed, i) alone
// (verify/world_sampler.h), outcomes are stored by trial index, and every statistic is
// computed from them in trial order afterwards, so the outcomes, and the report built from
// them, are the same bytes for any thread count.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "control/plan.h"
#include "io/task.h"
#include "verify/world_sampler.h"

namespace finemotion::verify {

struct CampaignOptions {
  long trials = 1000;
  std::uint64_t seed = 1;
  int threads = 0;  // 0: every core
  ModelError model_error;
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
  StrategyRun run;
  std::vector<TrialOutcome> trials;  // by trial index
};

struct CampaignResult {
  CampaignOptions options;
  int dimension = 2;                         // the task's
  std::vector<SampledWorld> worlds;          // by trial index
  std::vector<StrategyOutcomes> strategies;  // in the order given
  double wall_seconds = 0;                   // timing: not part of the deterministic report
};

// Called from the calling thread (never concurrently) with the trials finished so far.
using CampaignProgress = std::function<void(long done, long total)>;

// Runs every strategy in every world. Throws std::invalid_argument for bad options and
// io::InputError / std::invalid_argument for a plan that does not fit the task (checked
// before any trial runs).
CampaignResult RunCampaign(const io::Task& task, const std::vector<StrategyRun>& strategies,
                           const CampaignOptions& options, const CampaignProgress& progress = {});

}  // namespace finemotion::verify
