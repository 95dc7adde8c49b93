add_executable(finemotion_bench zone_map_bench.cc)
target_link_libraries(finemotion_bench PRIVATE finemotion::planner benchmark::benchmark
                      finemotion_compile_options)
