# One binary, finemotion_bench: every benchmark with its baseline in the same run.
add_executable(finemotion_bench bench_main.cc contact_bench.cc zone_map_bench.cc)
target_link_libraries(finemotion_bench PRIVATE finemotion::planner finemotion::contact
                      benchmark::benchmark finemotion_compile_options)
