// A block on an incline sticks iff tan(alpha) <= mu (PHYSICS.md §9: stiction is exact when
// the LCP is solved exactly) and slides down at g (sin(alpha) - mu cos(alpha)). The stacking
// block rests flush on the plate and GRAVITY is tilted by alpha (the plate stays level, so the
// exact contact model sees the same flat contact at every alpha). The block is 30 mm wide and
// 60 mm tall: it tips only when mu L / 2 > r (0.4 * 30 mm < 15 mm), so it slides, never tips.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "tests/physics/physics_scenarios.h"
#include "tests/support/sample_scale.h"

namespace finemotion::sim::physics {
namespace {

constexpr double kMu = 0.4;
// True sticking: after 1 s a stuck block has moved by rounding only (1000 steps of ~1e-19 m),
// a creeping one by far more than a nanometre.
constexpr double kStuckDisplacement = 1e-9;  // m
// A sliding block 1 % above the threshold accelerates at 0.04 m/s^2: 2 cm in 1 s.
constexpr double kSlidingDisplacement = 1e-3;  // m
// The acceptance bound on the sliding acceleration.
constexpr double kAccelerationRelTol = 0.01;

double Displacement(const RunRecord& run) {
  return (run.states.back().p_HP - run.states.front().p_HP).norm();
}

class InclineTest : public ::testing::TestWithParam<int> {};

TEST_P(InclineTest, SticksJustBelowFrictionAngleWithoutCreep) {
  const int dimension = GetParam();
  const RunRecord run = RunScenario(Incline(dimension, 0.99 * std::atan(kMu), kMu, 1000));
  EXPECT_EQ(run.failed_steps, 0);
  EXPECT_LT(Displacement(run), kStuckDisplacement);
  EXPECT_LT(run.states.back().q_HP.angularDistance(run.states.front().q_HP), kStuckDisplacement);
  std::cout << "[ figures ] " << dimension << "D incline at 0.99 atan(mu): displacement after 1 s "
            << Displacement(run) << " m\n";
}

TEST_P(InclineTest, SlidesJustAboveFrictionAngle) {
  const int dimension = GetParam();
  const RunRecord run = RunScenario(Incline(dimension, 1.01 * std::atan(kMu), kMu, 1000));
  EXPECT_EQ(run.failed_steps, 0);
  EXPECT_GT(Displacement(run), kSlidingDisplacement);
  EXPECT_LT(run.states.back().p_HP.x(), 0);  // down the slope
  std::cout << "[ figures ] " << dimension << "D incline at 1.01 atan(mu): displacement after 1 s "
            << Displacement(run) << " m\n";
}

TEST_P(InclineTest, SlidingAccelerationIsCoulomb) {
  // Clearly sliding: 10 degrees above the friction angle (21.8 deg).
  const int dimension = GetParam();
  const double alpha = std::atan(kMu) + 10 * M_PI / 180;
  const int steps = 100;  // 9 mm of sliding: the block stays on the 40 mm plate
  const RunRecord run = RunScenario(Incline(dimension, alpha, kMu, steps));
  EXPECT_EQ(run.failed_steps, 0);
  const double expected = kGravity * (std::sin(alpha) - kMu * std::cos(alpha));
  // Down the slope is -x; from rest v_n = a n h under a constant force.
  const double measured = -run.states.back().v_HCm_H.x() / (steps * kStep);
  const double error = std::abs(measured - expected) / expected;
  EXPECT_LT(error, kAccelerationRelTol);
  // The block stays on the plate: no velocity across it, no rotation.
  const Eigen::Vector3d up = dimension == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::abs(run.states.back().v_HCm_H.dot(up)), 1e-12);
  std::cout << "[ figures ] " << dimension << "D sliding acceleration " << measured
            << " m/s^2, Coulomb " << expected << ", relative error " << error << "\n";
}

TEST_P(InclineTest, MeasuredStickingThresholdIsTheFrictionAngle) {
  // Bisection on alpha: stuck iff the block moves less than kStuckDisplacement in 0.2 s.
  // Just above the threshold the acceleration is about g (alpha - atan mu) / cos(atan mu) ~
  // 10.6 m/s^2 per radian, so a 0.2 s run detects an excess of ~5e-9 rad: the bisection pins
  // atan(mu) to ~1e-8, and a creeping or early-slipping solver would miss by far more.
  constexpr double kThresholdRelTol = 1e-6;
  const int dimension = GetParam();
  double lo = 0.9 * std::atan(kMu), hi = 1.1 * std::atan(kMu);
  for (int i = 0; i < test_support::Samples(40) / 2 + 10; ++i) {
    const double mid = 0.5 * (lo + hi);
    // 0.2 s runs (0.02 s in the sanitizer build, whose wider bracket needs less resolution).
    const RunRecord run = RunScenario(Incline(dimension, mid, kMu, test_support::Samples(200)));
    (Displacement(run) < kStuckDisplacement ? lo : hi) = mid;
  }
  const double threshold = 0.5 * (lo + hi);
  const double error = std::abs(threshold / std::atan(kMu) - 1);
  // 30 halvings in Release; the sanitizer build's 12 leave a wider bracket, which bounds the
  // error there instead.
  EXPECT_LT(error, std::max(kThresholdRelTol, (hi - lo) / std::atan(kMu)));
  std::cout << "[ figures ] " << dimension << "D sticking threshold " << threshold
            << " rad, atan(mu) " << std::atan(kMu) << ", relative error " << error << "\n";
}

INSTANTIATE_TEST_SUITE_P(PlanarAndSpatial, InclineTest, ::testing::Values(2, 3),
                         [](const auto& info) { return info.param == 2 ? "planar" : "spatial"; });

}  // namespace
}  // namespace finemotion::sim::physics
