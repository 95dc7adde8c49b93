finemotion_add_library(geometry
  SOURCES demand.cc parts.cc
  PUBLIC_DEPS Eigen3::Eigen)
