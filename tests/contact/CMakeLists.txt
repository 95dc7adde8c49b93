finemotion_add_test(contact_test
  SOURCES
    box_contact_test.cc
    contact_figure_test.cc
    contact_state_test.cc
    cylinder_contact_test.cc
    disc_plate_contact_test.cc
    fcl_contact_test.cc
    friction_cone_test.cc
    partitioning_test.cc
    planar_contact_test.cc
    rotation_zone_test.cc
  DEPS finemotion::contact tinyxml2::tinyxml2)
