// A robust plan (DESIGN.md performance target: under 50 ms), per shipped task:
//   BM_Plan/<task>: planner::PlanTask with auto, the robust max–min included (the task is
//     loaded once, outside the loop).
//   BM_AnalyzeEntry/<task>: the entry analysis alone, the baseline every peg-in-hole plan
//     starts from (the difference is what choosing and certifying the plan costs).

#include <benchmark/benchmark.h>

#include <string>

#include "io/task_loader.h"
#include "planner/entry_analysis.h"
#include "planner/strategy.h"

namespace {

using namespace finemotion;

io::Task Load(const char* name) {
  return io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/" + name + ".yaml");
}

void BM_Plan(benchmark::State& state, const char* name) {
  const io::Task task = Load(name);
  for (auto _ : state) {
    planner::PlanResult result = planner::PlanTask(task);
    benchmark::DoNotOptimize(result.plan.phases.data());
  }
}

void BM_AnalyzeEntry(benchmark::State& state, const char* name) {
  const io::Task task = Load(name);
  for (auto _ : state) {
    planner::EntryAnalysis a = planner::AnalyzeEntry(task);
    benchmark::DoNotOptimize(&a);
  }
}

#define FM_PLAN_BENCH(task) \
  BENCHMARK_CAPTURE(BM_Plan, task, #task)->Name("BM_Plan/" #task)->Unit(benchmark::kMillisecond)
FM_PLAN_BENCH(planar_peg_in_hole);
FM_PLAN_BENCH(planar_two_point);
FM_PLAN_BENCH(cylinder_peg_in_hole);
FM_PLAN_BENCH(chamfered_peg_in_hole);
FM_PLAN_BENCH(box_peg_in_hole);
FM_PLAN_BENCH(stacking);
#undef FM_PLAN_BENCH
BENCHMARK_CAPTURE(BM_AnalyzeEntry, planar_two_point, "planar_two_point")
    ->Name("BM_AnalyzeEntry/planar_two_point")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AnalyzeEntry, cylinder_peg_in_hole, "cylinder_peg_in_hole")
    ->Name("BM_AnalyzeEntry/cylinder_peg_in_hole")
    ->Unit(benchmark::kMillisecond);

}  // namespace
