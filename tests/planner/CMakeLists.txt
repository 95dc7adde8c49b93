finemotion_add_test(planner_test
  SOURCES entry_analysis_test.cc entry_report_test.cc whitney_test.cc zone_map_test.cc
  DEPS finemotion::planner tinyxml2::tinyxml2)
