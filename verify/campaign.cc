#include "verify/campaign.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "control/plan_file.h"
#include "sim/rollout.h"

namespace finemotion::verify {
namespace {

// Trials per progress report and thread: small enough for a progress bar that moves, large
// enough that the threads are not idle between batches.
constexpr long kBatchPerThread = 8;

TrialOutcome Outcome(std::uint64_t trial, const control::Plan& plan, const sim::RolloutResult& r) {
  TrialOutcome o;
  o.trial = trial;
  o.success = r.success;
  o.reason = r.reason;
  o.time = r.time;
  o.max_force = r.max_force;
  o.final_depth = r.final_depth;
  o.phase_time.assign(plan.phases.size(), 0.0);
  o.phase_visited.assign(plan.phases.size(), false);
  for (const control::PhaseVisit& visit : r.execution.phases) {
    if (visit.phase < 0 || visit.phase >= static_cast<int>(plan.phases.size())) continue;
    o.phase_time[visit.phase] += visit.end - visit.start;
    o.phase_visited[visit.phase] = true;
  }
  return o;
}

}  // namespace

CampaignResult RunCampaign(const io::Task& task, const std::vector<StrategyRun>& strategies,
                           const CampaignOptions& options, const CampaignProgress& progress,
                           const std::string& task_source) {
  if (options.trials < 1) throw std::invalid_argument("a campaign needs at least one trial");
  const Shard& shard = options.shard;
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw std::invalid_argument("the shard must be K/N with 1 <= K <= N");
  }
  if (shard.count > options.trials) {
    throw std::invalid_argument("more shards than trials: every shard needs a trial");
  }
  if (options.threads < 0) throw std::invalid_argument("threads must be >= 0 (0: every core)");
  std::string why;
  if (!options.model_error.IsValid(&why)) throw std::invalid_argument(why);
  if (strategies.empty()) throw std::invalid_argument("a campaign needs at least one plan");
  for (const StrategyRun& run : strategies) control::ValidatePlanForTask(run.plan, task);

  const auto start = std::chrono::steady_clock::now();
  CampaignResult result;
  result.options = options;
  result.task_source = task_source;
  result.dimension = task.dimension;
  const long begin = shard.Begin(options.trials), end = shard.End(options.trials);
  const long n = end - begin;
  result.first_trial = begin;
  result.worlds.resize(n);
  result.strategies.resize(strategies.size());
  for (std::size_t s = 0; s < strategies.size(); ++s) {
    StrategyOutcomes& o = result.strategies[s];
    o.strategy = strategies[s].strategy;
    o.plan_source = strategies[s].source;
    for (const control::Phase& phase : strategies[s].plan.phases)
      o.phase_names.push_back(phase.name);
    o.trials.resize(n);
  }
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  const long batch = kBatchPerThread * threads;
  for (long first = 0; first < n; first += batch) {
    const long last = std::min(n, first + batch);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<long>(first, last), [&](const auto& range) {
        for (long i = range.begin(); i < range.end(); ++i) {
          const auto trial = static_cast<std::uint64_t>(begin + i);
          SampledWorld world = SampleWorld(task, options.seed, trial, options.model_error);
          const sim::RolloutOptions rollout = RolloutOptionsFor(world);
          for (std::size_t s = 0; s < strategies.size(); ++s) {
            const control::Plan& plan = strategies[s].plan;
            result.strategies[s].trials[i] =
                Outcome(trial, plan, sim::RunRollout(task, plan, rollout));
          }
          result.worlds[i] = std::move(world);
        }
      });
    });
    if (progress) progress(last, n);
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace finemotion::verify
