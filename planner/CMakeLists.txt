finemotion_add_library(planner
  SOURCES
    entry_analysis.cc
    entry_report.cc
    robust_max_min.cc
    two_point_margin.cc
    whitney.cc
    zone_map.cc
  PUBLIC_DEPS finemotion::io finemotion::geometry
  PRIVATE_DEPS NLopt::nlopt_cxx)
