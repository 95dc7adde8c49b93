// The scene: the true hole frame is where the body lives; wrenches and poses cross at the
// boundary. A tilted true plate with no friction is an incline: the body accelerates down it
// at g sin(alpha), which only works if gravity was carried into the true frame.

#include "sim/scene.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace finemotion::sim {
namespace {

constexpr double kStep = 1e-3;

io::Task PlanarPlate() {
  io::Task task;
  task.kind = io::TaskKind::kStacking;
  task.dimension = 2;
  task.peg = {geometry::PegShape::kRectangle, 15e-3, 20e-3, 0.2};
  task.base = geometry::Plate{40e-3, 10e-3};
  task.friction = {0.2, 0.6};
  return task;
}

TEST(Scene, FrictionDefaultsToTheMiddleOfTheRange) {
  EXPECT_DOUBLE_EQ(Scene(PlanarPlate()).mu(), 0.4);
  SceneOptions options;
  options.mu = 0.25;
  EXPECT_DOUBLE_EQ(Scene(PlanarPlate(), options).mu(), 0.25);
}

TEST(Scene, FrameChangesRoundTrip) {
  SceneOptions options;
  options.X_NT =
      Eigen::Translation3d(1e-3, -2e-3, 0) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ());
  const Scene scene(PlanarPlate(), options);
  FreeBodyState s;
  s.p_HP = Eigen::Vector3d(3e-3, 4e-3, 0);
  s.q_HP = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  s.v_HCm_H = Eigen::Vector3d(0.1, 0.2, 0);
  s.w_HP_H = Eigen::Vector3d(0, 0, 0.3);
  const FreeBodyState back = scene.ToNominal(scene.ToTrue(s));
  constexpr double kRoundTripTol = 1e-15;  // two products with an isometry
  EXPECT_LT((back.p_HP - s.p_HP).norm(), kRoundTripTol);
  EXPECT_LT(back.q_HP.angularDistance(s.q_HP), kRoundTripTol);
  EXPECT_LT((back.v_HCm_H - s.v_HCm_H).norm(), kRoundTripTol);
  // The true plate's origin, seen from the nominal frame, is X_NT's translation.
  EXPECT_LT((scene.ToNominal(FreeBodyState()).p_HP - Eigen::Vector3d(1e-3, -2e-3, 0)).norm(),
            kRoundTripTol);
  SceneOptions tilted;
  tilted.X_NT = Eigen::Isometry3d(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  EXPECT_THROW(Scene(PlanarPlate(), tilted), std::invalid_argument);
}

TEST(Scene, FrictionlessTiltedTruePlateIsAnIncline) {
  const double alpha = 0.1;  // rad, the true plate turned counter-clockwise
  SceneOptions options;
  options.mu = 0;
  options.X_NT =
      Eigen::Translation3d(2e-3, 1e-3, 0) * Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitZ());
  Scene scene(PlanarPlate(), options);
  scene.Reset(scene.ToNominal(FreeBodyState()));  // flush on the true plate
  const int steps = 200;
  SceneStep step;
  for (int i = 0; i < steps; ++i) step = scene.Step(AppliedWrench(), kStep);
  ASSERT_EQ(step.true_frame.status, ContactSolveStatus::kOk);
  // Down the true plate (its -x) at g sin(alpha); symplectic Euler: x_n = -a h^2 n (n+1) / 2.
  const double a = 9.81 * std::sin(alpha);
  constexpr double kIncline = 1e-12;  // m: 200 steps of rounding on millimetres
  EXPECT_NEAR(scene.state_T().p_HP.x(), -a * kStep * kStep * steps * (steps + 1) / 2, kIncline);
  EXPECT_NEAR(scene.state_T().p_HP.y(), 0, kIncline);
  EXPECT_NEAR(scene.state_T().v_HCm_H.x(), -a * steps * kStep, kIncline);
  // Reported in N: the same motion turned by alpha.
  const Eigen::Vector3d d_N = step.state_N.p_HP - Eigen::Vector3d(2e-3, 1e-3, 0);
  EXPECT_NEAR(d_N.x(), std::cos(alpha) * scene.state_T().p_HP.x(), kIncline);
  EXPECT_NEAR(d_N.y(), std::sin(alpha) * scene.state_T().p_HP.x(), kIncline);
}

TEST(Scene, WrenchIsAppliedInTheNominalFrame) {
  // Zero gravity, far from every contact, a push along nominal +x while the true frame is
  // turned by 90 degrees: in N the body accelerates along +x, in T along -y.
  SceneOptions options;
  options.mu = 0;
  options.gravity_N = Eigen::Vector3d::Zero();
  options.X_NT = Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Scene scene(PlanarPlate(), options);
  FreeBodyState start;
  start.p_HP = Eigen::Vector3d(0, 0.1, 0);  // in N, far above everything
  scene.Reset(start);
  AppliedWrench push;
  push.f_H = Eigen::Vector3d(1, 0, 0);
  const SceneStep step = scene.Step(push, kStep);
  EXPECT_NEAR(step.state_N.v_HCm_H.x(), kStep / 0.2, 1e-15);
  EXPECT_NEAR(step.state_N.v_HCm_H.y(), 0, 1e-15);
  EXPECT_NEAR(scene.state_T().v_HCm_H.y(), -kStep / 0.2, 1e-15);
}

}  // namespace
}  // namespace finemotion::sim
