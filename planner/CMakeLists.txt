finemotion_add_library(planner
  SOURCES
    entry_analysis.cc
    entry_report.cc
    whitney.cc
    zone_map.cc
  PUBLIC_DEPS finemotion::io finemotion::geometry)
