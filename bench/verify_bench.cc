// Campaign throughput (DESIGN.md target: 10 000 planar trials under 10 s and 10 000 3D trials
// under 60 s on 2 cores), per shipped peg task, with the task's planned (auto) strategy:
//   BM_VerifyTrial/<task>: one campaign trial, the world sampled and the plan run in it
//     (verify::SampleWorld + sim::RunRollout), trial index advancing, model error on.
//   BM_SampleWorld/<task>: the sampling alone, the baseline (what the campaign adds to the
//     simulator).
//   BM_VerifyCampaign/<task>/threads:T: a 32-trial campaign on T threads (items/s is trials
//     per second, the figure the report's timing gives).

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "io/task_loader.h"
#include "planner/strategy.h"
#include "sim/rollout.h"
#include "verify/campaign.h"
#include "verify/world_sampler.h"

namespace {

using namespace finemotion;

constexpr long kCampaignTrials = 32;

io::Task Load(const char* name) {
  return io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/" + name + ".yaml");
}

control::Plan Planned(const io::Task& task) { return planner::PlanTask(task).plan; }

void BM_VerifyTrial(benchmark::State& state, const char* name) {
  const io::Task task = Load(name);
  const control::Plan plan = Planned(task);
  std::uint64_t trial = 0;
  for (auto _ : state) {
    const verify::SampledWorld world = verify::SampleWorld(task, 1, trial++, {});
    const sim::RolloutResult r = sim::RunRollout(task, plan, verify::RolloutOptionsFor(world));
    benchmark::DoNotOptimize(r.time);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_SampleWorld(benchmark::State& state, const char* name) {
  const io::Task task = Load(name);
  std::uint64_t trial = 0;
  for (auto _ : state) {
    verify::SampledWorld world = verify::SampleWorld(task, 1, trial++, {});
    benchmark::DoNotOptimize(&world);
  }
}

void BM_VerifyCampaign(benchmark::State& state, const char* name) {
  const io::Task task = Load(name);
  const std::vector<verify::StrategyRun> runs = {{"auto", "planned", Planned(task)}};
  verify::CampaignOptions options;
  options.trials = kCampaignTrials;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const verify::CampaignResult r = verify::RunCampaign(task, runs, options);
    benchmark::DoNotOptimize(r.strategies.data());
  }
  state.SetItemsProcessed(state.iterations() * kCampaignTrials);
}

#define FM_VERIFY_BENCH(task)                                                    \
  BENCHMARK_CAPTURE(BM_VerifyTrial, task, #task)                                 \
      ->Name("BM_VerifyTrial/" #task)                                            \
      ->Unit(benchmark::kMillisecond);                                           \
  BENCHMARK_CAPTURE(BM_SampleWorld, task, #task)->Name("BM_SampleWorld/" #task); \
  BENCHMARK_CAPTURE(BM_VerifyCampaign, task, #task)                              \
      ->Name("BM_VerifyCampaign/" #task)                                         \
      ->ArgName("threads")                                                       \
      ->Arg(1)                                                                   \
      ->Arg(2)                                                                   \
      ->Unit(benchmark::kMillisecond)                                            \
      ->UseRealTime()

FM_VERIFY_BENCH(planar_peg_in_hole);
FM_VERIFY_BENCH(cylinder_peg_in_hole);
#undef FM_VERIFY_BENCH

}  // namespace
