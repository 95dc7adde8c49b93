finemotion_add_test(planner_test
  SOURCES entry_analysis_test.cc entry_report_test.cc whitney_test.cc zone_map_test.cc
    robust_max_min_test.cc two_point_margin_test.cc spatial_two_point_test.cc
  DEPS finemotion::planner finemotion::contact tinyxml2::tinyxml2)

# The strategies' conformance suite: plans checked by the strict reader, by Python's
# jsonschema (tests/tools/validate_json_schema.py) and by running them in the simulator.
finemotion_add_test(planner_strategy_test
  SOURCES strategy_test.cc
  DEPS finemotion::planner finemotion::sim finemotion::control)
target_compile_definitions(planner_strategy_test PRIVATE
  FINEMOTION_PYTHON3="${FINEMOTION_PYTHON3}")
