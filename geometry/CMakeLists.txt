finemotion_add_library(geometry
  SOURCES convex_region.cc demand.cc parts.cc pose.cc
  PUBLIC_DEPS Eigen3::Eigen
  # CGAL only in convex_region.cc; no public header includes it.
  PRIVATE_DEPS CGAL::CGAL)
