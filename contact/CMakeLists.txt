finemotion_add_library(contact
  SOURCES
    analytic_contact.cc
    box_contact.cc
    contact_figure.cc
    contact_figure_spatial.cc
    contact_report.cc
    contact_state.cc
    convex_penetration.cc
    cylinder_contact.cc
    detail/revolved_contact.cc
    disc_plate_contact.cc
    fcl_contact.cc
    friction_cone.cc
    partitioning.cc
    planar_contact.cc
    rotation_zone.cc
    stl_mesh.cc
    tessellation.cc
  PUBLIC_DEPS finemotion::geometry finemotion::io Eigen3::Eigen
  PRIVATE_DEPS fcl ccd)
