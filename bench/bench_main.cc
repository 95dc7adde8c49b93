// finemotion_bench: every benchmark of bench/ in one binary, so each runs beside its
// baseline on the same machine state (`finemotion_bench --benchmark_filter=...`).

#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
