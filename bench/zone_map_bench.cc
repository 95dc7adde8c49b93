// Entry-zone map throughput (DESIGN.md target: at least 1e6 cells per second).
// BM_ZoneMap is the library's path (thresholds once per clearance column); the baseline
// BM_ZoneMapPerCell computes the thresholds afresh for every cell, as a naive map would.
// BM_CalcZoneMap adds what the command does besides (validation, boundary curves).

#include <benchmark/benchmark.h>

#include <cstdint>
#include <numbers>
#include <vector>

#include "planner/entry_analysis.h"
#include "planner/zone_map.h"

namespace {

using namespace finemotion::planner;

ZoneMapSpec BenchSpec(int grid) {
  ZoneMapSpec spec;
  spec.hole_shape = finemotion::geometry::HoleShape::kSlot;
  spec.peg_radius = 10e-3;
  spec.mu = 0.3;
  spec.theta_unc = {0.0, 0.5 * std::numbers::pi / 180.0, 1.0 * std::numbers::pi / 180.0};
  spec.clearance_max = 60e-6;
  spec.delta_max = 0.4e-3;
  spec.clearance_cells = grid;
  spec.delta_cells = grid;
  return spec;
}

void BM_ZoneMap(benchmark::State& state) {
  const ZoneMapSpec spec = BenchSpec(static_cast<int>(state.range(0)));
  std::vector<EntryClass> cells;
  for (auto _ : state) {
    LabelZoneCells(spec, cells);
    benchmark::DoNotOptimize(cells.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(cells.size()));
}
BENCHMARK(BM_ZoneMap)->Arg(100)->Arg(400)->Arg(1000);

// The whole map as `finemotion zones` computes it: validation, cells and boundary curves.
void BM_CalcZoneMap(benchmark::State& state) {
  const ZoneMapSpec spec = BenchSpec(static_cast<int>(state.range(0)));
  std::int64_t cells = 0;
  for (auto _ : state) {
    const ZoneMap map = CalcZoneMap(spec);
    cells = static_cast<std::int64_t>(map.cells.size());
    benchmark::DoNotOptimize(map.cells.data());
  }
  state.SetItemsProcessed(state.iterations() * cells);
}
BENCHMARK(BM_CalcZoneMap)->Arg(120)->Arg(1000);

void BM_ZoneMapPerCell(benchmark::State& state) {
  const ZoneMapSpec spec = BenchSpec(static_cast<int>(state.range(0)));
  const int n = spec.clearance_cells;
  std::vector<EntryClass> cells(spec.theta_unc.size() * static_cast<std::size_t>(n) * n);
  const double dc = spec.clearance_max / n;
  const double dd = spec.delta_max / n;
  for (auto _ : state) {
    std::size_t k = 0;
    for (double theta_u : spec.theta_unc) {
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const double R = spec.peg_radius + (i + 0.5) * dc;
          cells[k++] =
              Classify((j + 0.5) * dd,
                       CalcEntryThresholds(spec.hole_shape, spec.peg_radius, R, spec.mu, theta_u));
        }
      }
    }
    benchmark::DoNotOptimize(cells.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(cells.size()));
}
BENCHMARK(BM_ZoneMapPerCell)->Arg(100)->Arg(400);

}  // namespace
