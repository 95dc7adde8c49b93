# The simulator's parts: Lemke against brute force, the contact step on closed forms, the free
# body and the scene.
finemotion_add_test(sim_test
  SOURCES
    contact_dynamics_test.cc
    free_body_test.cc
    lcp_test.cc
    scene_test.cc
  DEPS finemotion::sim)

# The plants the plan executor drives (free object, arm), the wrist sensor, and rollouts of the
# shipped plans.
finemotion_add_test(sim_plant_test
  SOURCES
    arm_plant_test.cc
    ft_sensor_test.cc
    rollout_test.cc
  DEPS finemotion::sim)
