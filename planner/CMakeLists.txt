finemotion_add_library(planner
  SOURCES
    baseline_strategies.cc
    direct_strategy.cc
    entry_analysis.cc
    entry_report.cc
    one_point_strategy.cc
    plan_builder.cc
    plan_report.cc
    robust_max_min.cc
    section.cc
    stacking_strategy.cc
    strategy.cc
    two_point_strategy.cc
    spatial_margin.cc
    spatial_two_point.cc
    two_point_margin.cc
    whitney.cc
    zone_map.cc
    zone_map_figure.cc
  PUBLIC_DEPS finemotion::io finemotion::geometry finemotion::control
  PRIVATE_DEPS NLopt::nlopt_cxx)
