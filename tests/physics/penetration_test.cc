// Penetration stays below 1e-7 m at 10 mm scale with 1 um radial clearance (PHYSICS.md §9): a
// cylinder of radius 10 mm in a hole of radius 10.001 mm, pushed down and sideways at its
// top, slides down the wall, tilts into two-point contact and lands on the bottom. After
// every step the exact contact model is asked for every feature gap below zero.

#include <gtest/gtest.h>

#include <iostream>

#include "tests/physics/physics_scenarios.h"
#include "tests/support/sample_scale.h"

namespace finemotion::sim::physics {
namespace {

constexpr double kMaxPenetration = 1e-7;  // m, the acceptance bound

TEST(Penetration, TightCylinderNeverPenetratesMoreThan100nm) {
  const RunRecord run = RunScenario(TightCylinder(test_support::Samples(2000)));
  EXPECT_EQ(run.failed_steps, 0);
  EXPECT_GE(run.min_gap, -kMaxPenetration);
  // It did get there: down on the bottom (30 mm deep) and against the wall.
  EXPECT_LT(run.states.back().p_HP.z(), -29e-3);
  EXPECT_GT(run.max_contacts, 1);
  std::cout << "[ figures ] 1 um clearance: max penetration "
            << (run.min_gap < 0 ? -run.min_gap : 0) << " m, up to " << run.max_contacts
            << " contacts in one step\n";
}

}  // namespace
}  // namespace finemotion::sim::physics
