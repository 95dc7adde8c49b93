finemotion_add_test(geometry_test
  SOURCES parts_test.cc
  DEPS finemotion::geometry)
