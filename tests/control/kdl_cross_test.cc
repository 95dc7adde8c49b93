// PUMA 560 and arm7 against KDL (an independent implementation): mass matrix, C q̇, g, the
// tip Jacobian and the tip pose, at random states.

#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "control/robot_dynamics.h"
#include "control/robot_loader.h"
#include "tests/control/kdl_chain.h"
#include "tests/support/sample_scale.h"

namespace finemotion::control {
namespace {

// Two double-precision implementations of the same recursions: only rounding (~1e-15 of
// values of order 10) separates them; the acceptance bound is 1e-10.
constexpr double kKdlTol = 1e-10;

class KdlCrossTest : public ::testing::TestWithParam<const char*> {};

TEST_P(KdlCrossTest, MatchesKdl) {
  const RobotModel model = LoadRobot(GetParam());
  RobotData data = MakeData(model);
  const KDL::Chain chain = test_support::MakeKdlChain(model);
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), model.nv);
  const KDL::Vector gravity(model.gravity_W.x(), model.gravity_W.y(), model.gravity_W.z());
  KDL::ChainDynParam dyn(chain, gravity);
  KDL::ChainJntToJacSolver jac_solver(chain);
  KDL::ChainFkSolverPos_recursive fk_solver(chain);
  const int n = model.nv;
  KDL::JntArray q(n), qd(n), coriolis(n), grav(n);
  KDL::JntSpaceInertiaMatrix M(n);
  KDL::Jacobian kdl_J(n);
  KDL::Frame tip;

  std::mt19937 rng(560);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-2.0, 2.0);
  double worst_M = 0, worst_b = 0, worst_g = 0, worst_J = 0, worst_X = 0;
  for (int k = 0; k < test_support::Samples(200); ++k) {
    Eigen::VectorXd q_e(n), qd_e(n);
    for (int i = 0; i < n; ++i) {
      q_e(i) = q(i) = angle(rng);
      qd_e(i) = qd(i) = rate(rng);
    }
    CalcJointSpaceModel(model, q_e, qd_e, data);
    Jacobian J;
    CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
    const Eigen::Isometry3d X_WT = CalcLinkPose(model, data, model.tip_frame);

    ASSERT_GE(dyn.JntToMass(q, M), 0);
    ASSERT_GE(dyn.JntToCoriolis(q, qd, coriolis), 0);
    ASSERT_GE(dyn.JntToGravity(q, grav), 0);
    ASSERT_GE(jac_solver.JntToJac(q, kdl_J), 0);
    ASSERT_GE(fk_solver.JntToCart(q, tip), 0);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        worst_M = std::max(worst_M, std::abs(data.mass_matrix(i, j) - M(i, j)));
      }
      worst_b = std::max(worst_b, std::abs(data.bias(i) - coriolis(i)));
      worst_g = std::max(worst_g, std::abs(data.gravity(i) - grav(i)));
      for (int r = 0; r < 6; ++r) worst_J = std::max(worst_J, std::abs(J(r, i) - kdl_J(r, i)));
    }
    for (int r = 0; r < 3; ++r) {
      worst_X = std::max(worst_X, std::abs(X_WT.translation()(r) - tip.p(r)));
      for (int c = 0; c < 3; ++c) {
        worst_X = std::max(worst_X, std::abs(X_WT.linear()(r, c) - tip.M(r, c)));
      }
    }
  }
  RecordProperty("max_error_mass_matrix", std::to_string(worst_M));
  std::printf("%s vs KDL, max abs errors: M %.3g, C qd %.3g, g %.3g, J %.3g, X_WT %.3g\n",
              GetParam(), worst_M, worst_b, worst_g, worst_J, worst_X);
  EXPECT_LT(worst_M, kKdlTol);
  EXPECT_LT(worst_b, kKdlTol);
  EXPECT_LT(worst_g, kKdlTol);
  EXPECT_LT(worst_J, kKdlTol);
  EXPECT_LT(worst_X, kKdlTol);
}

INSTANTIATE_TEST_SUITE_P(Robots, KdlCrossTest, ::testing::Values("puma560", "arm7"));

}  // namespace
}  // namespace finemotion::control
