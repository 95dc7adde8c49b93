// Passive contact never gains energy (PHYSICS.md §9): with gravity the only applied force, a
// block dropped tilted onto the plate with a sideways velocity bounces on its corners, slides
// and comes to rest; its kinetic plus potential energy must never rise from one step to the
// next beyond rounding. (Why it cannot: docs/simulator.md, "energy".)

#include <gtest/gtest.h>

#include <iostream>

#include "tests/physics/physics_scenarios.h"
#include "tests/support/sample_scale.h"

namespace finemotion::sim::physics {
namespace {

class EnergyTest : public ::testing::TestWithParam<int> {};

TEST_P(EnergyTest, DroppedBlockNeverGainsEnergy) {
  const int dimension = GetParam();
  const RunRecord run = RunScenario(Drop(dimension, test_support::Samples(1500)));
  EXPECT_EQ(run.failed_steps, 0);
  // Rounding of an energy of ~0.1 J (potential mg y with y ~ 30 mm): a few eps of it.
  const double scale = std::abs(run.energy.front());
  const double kRounding = 1e-13 * scale;
  EXPECT_LE(run.max_energy_increase, kRounding);
  // It did bounce and slide: energy was lost, and it ends at rest.
  EXPECT_LT(run.energy.back(), run.energy.front());
  std::cout << "[ figures ] " << dimension << "D drop: max energy rise over one step "
            << run.max_energy_increase << " J (energy " << run.energy.front() << " -> "
            << run.energy.back() << " J), min gap " << run.min_gap << " m\n";
}

INSTANTIATE_TEST_SUITE_P(PlanarAndSpatial, EnergyTest, ::testing::Values(2, 3),
                         [](const auto& info) { return info.param == 2 ? "planar" : "spatial"; });

}  // namespace
}  // namespace finemotion::sim::physics
