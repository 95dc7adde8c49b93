finemotion_add_library(sim
  SOURCES
    arm_plant.cc
    contact_dynamics.cc
    free_body.cc
    free_body_plant.cc
    ft_sensor.cc
    lcp.cc
    rollout.cc
    rollout_report.cc
    scene.cc
  PUBLIC_DEPS finemotion::contact finemotion::control finemotion::io finemotion::geometry
              Eigen3::Eigen)
