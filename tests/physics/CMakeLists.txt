# The simulator's physics validation suite (PHYSICS.md §8-9, docs/simulator.md): incline
# sticking and sliding, wedging, penetration at 1 um clearance, passive energy, friction cones,
# determinism. Closed forms and physical laws only.
finemotion_add_test(physics_test
  SOURCES
    energy_test.cc
    friction_cone_test.cc
    incline_test.cc
    penetration_test.cc
    physics_scenarios.cc
    determinism_test.cc
    wedging_test.cc
  DEPS finemotion::sim)
