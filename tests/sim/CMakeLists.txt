# The simulator's parts: Lemke against brute force, the contact step on closed forms, the free
# body and the scene.
finemotion_add_test(sim_test
  SOURCES
    contact_dynamics_test.cc
    free_body_test.cc
    lcp_test.cc
    scene_test.cc
  DEPS finemotion::sim)

# The plants the plan executor drives (free object, arm), the inertia an arm adds at the peg,
# the wrist sensor, and rollouts of the shipped plans.
finemotion_add_test(sim_plant_test
  SOURCES
    apparent_inertia_test.cc
    arm_plant_test.cc
    ft_sensor_test.cc
    rollout_test.cc
  DEPS finemotion::sim)

# The MuJoCo engine: the export loads in MuJoCo without warnings and puts the surfaces where
# the task does; the MuJoCo plant against physical laws and the native plant. Only where this
# build has MuJoCo; its own calls go straight to MuJoCo's API (an independent loader).
if(FINEMOTION_MUJOCO)
  finemotion_add_test(sim_mujoco_test
    SOURCES mjcf_arm_test.cc mjcf_export_test.cc mujoco_plant_test.cc
    DEPS finemotion::sim mujoco::mujoco)
endif()
