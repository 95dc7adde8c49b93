finemotion_add_test(planner_test
  SOURCES entry_analysis_test.cc entry_report_test.cc whitney_test.cc zone_map_test.cc
    robust_max_min_test.cc two_point_margin_test.cc
  DEPS finemotion::planner finemotion::contact tinyxml2::tinyxml2)
