// Every contact impulse stays in its friction cone: normal >= 0 and |tangential| <= mu normal
// (the inscribed polyhedral cone lies inside the Coulomb cone, so this holds for every edge
// combination), checked on every step of every scenario of the suite.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "tests/physics/physics_scenarios.h"
#include "tests/support/sample_scale.h"

namespace finemotion::sim::physics {
namespace {

// Beyond the relative rounding (kConeRelTol), where mu n is itself rounding (a contact
// carrying ~0): a few eps of the 1e-3 N s impulses.
constexpr double kConeAbsTol = 1e-17;  // N s

TEST(FrictionCone, EveryImpulseOfEveryScenarioIsInsideTheCone) {
  const std::vector<Scenario> scenarios = {Incline(2, 0.99 * std::atan(0.4), 0.4, 500),
                                           Incline(3, 0.99 * std::atan(0.4), 0.4, 500),
                                           Incline(2, std::atan(0.4) + 0.2, 0.4, 100),
                                           Incline(3, std::atan(0.4) + 0.2, 0.4, 100),
                                           TwoPointSlot(1.0, 5, 300),
                                           TwoPointSlot(0.2, 5, 50),
                                           TightCylinder(test_support::Samples(1000)),
                                           Drop(2, test_support::Samples(1000)),
                                           Drop(3, test_support::Samples(1000))};
  double worst = 0;
  for (const Scenario& s : scenarios) {
    const RunRecord run = RunScenario(s);
    EXPECT_EQ(run.failed_steps, 0) << s.name;
    EXPECT_LE(run.max_relative_cone_violation, kConeRelTol) << s.name;
    EXPECT_LE(run.max_cone_violation, kConeAbsTol) << s.name;
    worst = std::max(worst, run.max_relative_cone_violation);
  }
  std::cout << "[ figures ] max relative cone violation (|t| - mu n) / (mu n): " << worst << "\n";
}

}  // namespace
}  // namespace finemotion::sim::physics
