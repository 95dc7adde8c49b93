// Whitney's wedging (PHYSICS.md §8): a planar peg in two-point contact in a slot - its
// bottom-right corner on the right wall, its left side on the left mouth edge - is wedged iff
// l / D < mu; wedged, a steady downward push does not move it; otherwise it slides in.
//
// The numbers: peg half-width r = 10 mm, slot half-width R = 10.5 mm (D = 21 mm), tilt
// theta = 5 deg. Two-point geometry D = d cos(theta) + s sin(theta) gives s = 12.35 mm along
// the side, the bottom centre l = s cos(theta) - r sin(theta) = 11.43 mm deep: l / D = 0.544.
// mu = 1.0 is far above it (wedged), mu = 0.2 far below (slides): the classification does
// not hang on the small-angle form of the criterion. The push (5 N down at the bottom centre,
// plus gravity) has no moment about the tip, so Whitney's jamming diagram (|M / (r F)| < lambda)
// never jams the sliding peg: what holds the wedged one is wedging alone.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "tests/physics/physics_scenarios.h"

namespace finemotion::sim::physics {
namespace {

constexpr double kPush = 5;  // N

TEST(Wedging, StartPoseIsExactTwoPointContact) {
  const Scenario s = TwoPointSlot(1.0, kPush, 0);
  const contact::AnalyticContact model(s.task);
  const auto contacts = model.FindContacts(s.start.X_HP(), 1e-9);
  int touching = 0;
  for (const auto& c : contacts) {
    if (std::abs(c.gap) < 1e-15) ++touching;  // rounding of the closed-form pose
  }
  EXPECT_EQ(touching, 2);
  const double depth = -s.start.p_HP.y();
  EXPECT_NEAR(depth / 21e-3, 0.544, 0.001);
}

TEST(Wedging, WedgedPegStaysUnderSteadyPush) {
  constexpr double kStuck = 1e-9;  // m and rad after 1 s: true sticking, no creep
  const RunRecord run = RunScenario(TwoPointSlot(1.0, kPush, 1000));
  EXPECT_EQ(run.failed_steps, 0);
  double max_move = 0, max_turn = 0;
  for (const FreeBodyState& s : run.states) {
    max_move = std::max(max_move, (s.p_HP - run.states.front().p_HP).norm());
    max_turn = std::max(max_turn, s.q_HP.angularDistance(run.states.front().q_HP));
  }
  EXPECT_LT(max_move, kStuck);
  EXPECT_LT(max_turn, kStuck);
  std::cout << "[ figures ] wedged (l/D = 0.544 < mu = 1): max displacement " << max_move
            << " m, max rotation " << max_turn << " rad over 1 s\n";
}

TEST(Wedging, UnwedgedPegSlidesIn) {
  constexpr double kSlidIn = 1e-3;  // m deeper within 50 ms
  const RunRecord run = RunScenario(TwoPointSlot(0.2, kPush, 50));
  EXPECT_EQ(run.failed_steps, 0);
  const double deeper = run.states.front().p_HP.y() - run.states.back().p_HP.y();
  EXPECT_GT(deeper, kSlidIn);
  std::cout << "[ figures ] not wedged (l/D = 0.544 > mu = 0.2): " << deeper
            << " m deeper after 50 ms\n";
}

}  // namespace
}  // namespace finemotion::sim::physics
