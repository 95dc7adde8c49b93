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

// The first `count` trials of `r`.
CampaignResult Prefix(const CampaignResult& r, long count) {
  CampaignResult p;
  p.options = r.options;
  p.task_source = r.task_source;
  p.dimension = r.dimension;
  p.first_trial = r.first_trial;
  p.worlds.assign(r.worlds.begin(), r.worlds.begin() + count);
  for (const StrategyOutcomes& s : r.strategies) {
    StrategyOutcomes o;
    o.strategy = s.strategy;
    o.plan_source = s.plan_source;
    o.phase_names = s.phase_names;
    o.trials.assign(s.trials.begin(), s.trials.begin() + count);
    p.strategies.push_back(std::move(o));
  }
  p.wall_seconds = r.wall_seconds;
  return p;
}

}  // namespace

std::string ResumeMismatch(const CampaignResult& finished, const CampaignOptions& options,
                           const std::vector<StrategyRun>& strategies, int dimension) {
  const CampaignOptions& f = finished.options;
  if (f.seed != options.seed) return "its seed differs";
  if (f.trials != options.trials) return "its trial count differs";
  if (f.shard.index != options.shard.index || f.shard.count != options.shard.count) {
    return "its shard differs";
  }
  if (f.model_error.mass != options.model_error.mass ||
      f.model_error.com != options.model_error.com) {
    return "its model error differs";
  }
  if (finished.dimension != dimension) return "its task's dimension differs";
  if (f.engine != options.engine) return "its engine differs";
  if (f.robot != options.robot) return "its robot differs";
  if (finished.first_trial != options.shard.Begin(options.trials)) {
    return "it does not start at the shard's first trial";
  }
  const long n = options.shard.End(options.trials) - options.shard.Begin(options.trials);
  if (static_cast<long>(finished.worlds.size()) > n) return "it has more trials than the shard";
  if (finished.strategies.size() != strategies.size()) return "its strategies differ";
  for (std::size_t s = 0; s < strategies.size(); ++s) {
    const StrategyOutcomes& o = finished.strategies[s];
    std::vector<std::string> phases;
    for (const control::Phase& phase : strategies[s].plan.phases) phases.push_back(phase.name);
    if (o.strategy != strategies[s].strategy || o.plan_source != strategies[s].source ||
        o.phase_names != phases) {
      return "its strategies differ";
    }
  }
  return "";
}

CampaignResult RunCampaign(const io::Task& task, const std::vector<StrategyRun>& strategies,
                           const CampaignOptions& options, const CampaignProgress& progress,
                           const std::string& task_source, const CampaignCheckpoint& checkpoint) {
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
  long done = 0;
  double earlier = 0;  // s: the wall time of the run a checkpoint resumes
  if (checkpoint.resume != nullptr) {
    const CampaignResult& finished = *checkpoint.resume;
    const std::string why_not = ResumeMismatch(finished, options, strategies, task.dimension);
    if (!why_not.empty()) throw std::invalid_argument("cannot resume this campaign: " + why_not);
    done = static_cast<long>(finished.worlds.size());
    std::copy(finished.worlds.begin(), finished.worlds.end(), result.worlds.begin());
    for (std::size_t s = 0; s < strategies.size(); ++s) {
      const auto& t = finished.strategies[s].trials;
      std::copy(t.begin(), t.end(), result.strategies[s].trials.begin());
    }
    earlier = finished.wall_seconds;
  }
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  const long batch = kBatchPerThread * threads;
  auto elapsed = [&] {
    return earlier +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double last_checkpoint = elapsed();
  if (progress && done > 0) progress(done, n);
  for (long first = done; first < n; first += batch) {
    const long last = std::min(n, first + batch);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<long>(first, last), [&](const auto& range) {
        for (long i = range.begin(); i < range.end(); ++i) {
          const auto trial = static_cast<std::uint64_t>(begin + i);
          SampledWorld world = SampleWorld(task, options.seed, trial, options.model_error);
          sim::RolloutOptions rollout = RolloutOptionsFor(world);
          rollout.engine = options.engine;
          rollout.arm = options.arm;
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
    if (checkpoint.write && last < n && elapsed() - last_checkpoint >= checkpoint.interval_s) {
      result.wall_seconds = elapsed();
      checkpoint.write(Prefix(result, last));
      last_checkpoint = elapsed();
    }
  }
  result.wall_seconds = elapsed();
  return result;
}

}  // namespace finemotion::verify
