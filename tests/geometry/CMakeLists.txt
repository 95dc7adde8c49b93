finemotion_add_test(geometry_test
  SOURCES convex_region_test.cc parts_test.cc
  DEPS finemotion::geometry)
