finemotion_add_library(sim
  SOURCES
    apparent_inertia.cc
    arm_mount.cc
    arm_plant.cc
    contact_dynamics.cc
    free_body.cc
    free_body_plant.cc
    ft_sensor.cc
    lcp.cc
    mjcf_export.cc
    mujoco_plant.cc
    rollout.cc
    rollout_report.cc
    scene.cc
  PUBLIC_DEPS finemotion::contact finemotion::control finemotion::io finemotion::geometry
              Eigen3::Eigen)
# MuJoCo reaches one file (mujoco_plant.cc); a build without it compiles the same file as an
# engine that says so (FINEMOTION_WITH_MUJOCO, cmake/FinemotionDependencies.cmake).
if(FINEMOTION_MUJOCO)
  target_link_libraries(finemotion_sim PRIVATE mujoco::mujoco)
  set_source_files_properties(mujoco_plant.cc PROPERTIES COMPILE_DEFINITIONS FINEMOTION_WITH_MUJOCO=1)
endif()
