// Property tests of the rigid-body algorithms on every kind of model (tests/control/
// model_zoo.h), each against something independent: finite differences of the forward
// kinematics, the identity RNEA = A v̇ + b + g between two algorithms (RNEA and CRBA), and the
// power balance q̇ᵀ b = ½ q̇ᵀ Ȧ q̇ (the skew symmetry of Ȧ − 2C) with Ȧ by finite differences.

#include "control/robot_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <random>

#include "tests/control/model_zoo.h"
#include "tests/support/sample_scale.h"

namespace finemotion::control {
namespace {

using test_support::AllModels;
using test_support::Samples;

// Identities between two exact algorithms: only rounding separates them (values of order 10,
// sums of tens of products), relative to max(1, |value|).
constexpr double kIdentityTol = 1e-9;
// Central differences with step h: truncation ~h² |f'''| ≈ 1e-12, rounding ~eps |f| / h ≈
// 1e-10 for h = 1e-6; 1e-7 leaves margin for the largest arms.
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-7;

struct State {
  Eigen::VectorXd q, v, vdot;
};

State RandomState(const RobotModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-1.5, 1.5);
  State s;
  s.q.resize(model.nq);
  for (int i = 0; i < model.nq; ++i) s.q(i) = angle(rng);
  if (model.kind == RobotKind::kFreeBody) s.q.tail<4>().normalize();
  s.v.resize(model.nv);
  s.vdot.resize(model.nv);
  for (int i = 0; i < model.nv; ++i) {
    s.v(i) = rate(rng);
    s.vdot(i) = rate(rng);
  }
  return s;
}

double RelError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

Eigen::VectorXd Step(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                     double dt) {
  Eigen::VectorXd next(model.nq);
  IntegrateConfiguration(model, q, v, dt, next);
  return next;
}

// The rotation vector of R_a R_bᵀ (small angles).
Eigen::Vector3d RotationDifference(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const Eigen::AngleAxisd aa(R_a * R_b.transpose());
  return aa.angle() * aa.axis();
}

TEST(RobotDynamics, InverseDynamicsEqualsMassMatrixPlusBiasPlusGravity) {
  std::mt19937 rng(20240401);
  for (auto& [name, model] : AllModels()) {
    RobotData data = MakeData(model);
    double worst = 0;
    for (int k = 0; k < Samples(200); ++k) {
      const State s = RandomState(model, rng);
      CalcForwardKinematics(model, s.q, data);
      CalcMassMatrix(model, data);
      CalcBias(model, data, s.v);
      CalcGravity(model, data);
      CalcInverseDynamics(model, data, s.v, s.vdot);
      const Eigen::VectorXd expected = data.mass_matrix * s.vdot + data.bias + data.gravity;
      worst = std::max(worst, RelError(data.tau, expected));
    }
    EXPECT_LT(worst, kIdentityTol) << name;
  }
}

TEST(RobotDynamics, OneCallModelEqualsTheSeparateCalls) {
  std::mt19937 rng(7);
  for (auto& [name, model] : AllModels()) {
    RobotData together = MakeData(model);
    RobotData apart = MakeData(model);
    const State s = RandomState(model, rng);
    CalcJointSpaceModel(model, s.q, s.v, together);
    CalcForwardKinematics(model, s.q, apart);
    CalcGravity(model, apart);
    CalcBias(model, apart, s.v);
    CalcMassMatrix(model, apart);
    EXPECT_LT(RelError(together.mass_matrix, apart.mass_matrix), kIdentityTol) << name;
    EXPECT_LT(RelError(together.bias, apart.bias), kIdentityTol) << name;
    EXPECT_LT(RelError(together.gravity, apart.gravity), kIdentityTol) << name;
  }
}

TEST(RobotDynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(11);
  for (auto& [name, model] : AllModels()) {
    RobotData data = MakeData(model);
    for (int k = 0; k < Samples(100); ++k) {
      const State s = RandomState(model, rng);
      CalcForwardKinematics(model, s.q, data);
      CalcMassMatrix(model, data);
      const Eigen::MatrixXd A = data.mass_matrix;
      ASSERT_LT(RelError(A, A.transpose()), kIdentityTol) << name;
      const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues()(0);
      ASSERT_GT(smallest, 0) << name;
    }
  }
}

TEST(RobotDynamics, JacobianMatchesFiniteDifferencesOfKinematics) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> coordinate(-0.3, 0.3);
  for (auto& [name, model] : AllModels()) {
    RobotData data = MakeData(model);
    double worst = 0;
    for (int k = 0; k < Samples(50); ++k) {
      const State s = RandomState(model, rng);
      const Eigen::Vector3d p_LP(coordinate(rng), coordinate(rng), coordinate(rng));
      for (int frame = 0; frame < static_cast<int>(model.frames.size()); ++frame) {
        CalcForwardKinematics(model, s.q, data);
        Jacobian J;
        CalcJacobian(model, data, frame, p_LP, J);
        CalcForwardKinematics(model, Step(model, s.q, s.v, kFdStep), data);
        const Eigen::Isometry3d X_plus = CalcLinkPose(model, data, frame);
        CalcForwardKinematics(model, Step(model, s.q, s.v, -kFdStep), data);
        const Eigen::Isometry3d X_minus = CalcLinkPose(model, data, frame);
        Vector6 fd;
        fd << (X_plus * p_LP - X_minus * p_LP) / (2 * kFdStep),
            RotationDifference(X_plus.linear(), X_minus.linear()) / (2 * kFdStep);
        worst = std::max(worst, RelError(J * s.v, fd));
      }
    }
    EXPECT_LT(worst, kFdTol) << name;
  }
}

TEST(RobotDynamics, JacobianDotTimesVMatchesFiniteDifferences) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> coordinate(-0.3, 0.3);
  for (auto& [name, model] : AllModels()) {
    RobotData data = MakeData(model);
    double worst = 0;
    for (int k = 0; k < Samples(50); ++k) {
      const State s = RandomState(model, rng);
      const Eigen::Vector3d p_LP(coordinate(rng), coordinate(rng), coordinate(rng));
      const int frame = model.tip_frame;
      CalcForwardKinematics(model, s.q, data);
      const Vector6 jdot_v = CalcJacobianDotTimesV(model, data, frame, p_LP, s.v);
      // Along q(t) = q ⊕ v t with v constant, d/dt (J v) is exactly J̇ v.
      Jacobian J_plus, J_minus;
      CalcForwardKinematics(model, Step(model, s.q, s.v, kFdStep), data);
      CalcJacobian(model, data, frame, p_LP, J_plus);
      CalcForwardKinematics(model, Step(model, s.q, s.v, -kFdStep), data);
      CalcJacobian(model, data, frame, p_LP, J_minus);
      const Vector6 fd = (J_plus - J_minus) * s.v / (2 * kFdStep);
      worst = std::max(worst, RelError(jdot_v, fd));
    }
    EXPECT_LT(worst, kFdTol) << name;
  }
}

// dT/dt = q̇ᵀ A q̈ + ½ q̇ᵀ Ȧ q̇ and the power balance dT/dt = q̇ᵀ (Γ − g) = q̇ᵀ (A q̈ + b) give
// q̇ᵀ b = ½ q̇ᵀ Ȧ q̇: b is checked against A alone, with Ȧ by central differences.
TEST(RobotDynamics, BiasObeysThePowerBalance) {
  std::mt19937 rng(19);
  for (auto& [name, model] : AllModels()) {
    RobotData data = MakeData(model);
    double worst = 0;
    for (int k = 0; k < Samples(100); ++k) {
      const State s = RandomState(model, rng);
      CalcForwardKinematics(model, s.q, data);
      CalcBias(model, data, s.v);
      const double power = s.v.dot(data.bias);
      CalcForwardKinematics(model, Step(model, s.q, s.v, kFdStep), data);
      CalcMassMatrix(model, data);
      const Eigen::MatrixXd A_plus = data.mass_matrix;
      CalcForwardKinematics(model, Step(model, s.q, s.v, -kFdStep), data);
      CalcMassMatrix(model, data);
      const Eigen::MatrixXd A_dot = (A_plus - data.mass_matrix) / (2 * kFdStep);
      const double expected = 0.5 * s.v.dot(A_dot * s.v);
      worst = std::max(worst, std::abs(power - expected) / std::max(1.0, std::abs(expected)));
    }
    EXPECT_LT(worst, kFdTol) << name;
  }
}

// g is the gradient of the potential energy V = −Σ m_k g·c_k: g = ∂V/∂q, by differences
// along each coordinate (trees; the free body's g is its closed form, free_body_test.cc).
TEST(RobotDynamics, GravityIsTheGradientOfThePotential) {
  std::mt19937 rng(23);
  for (auto& [name, model] : AllModels()) {
    if (model.kind != RobotKind::kTree) continue;
    RobotData data = MakeData(model);
    const auto potential = [&](const Eigen::VectorXd& q) {
      CalcForwardKinematics(model, q, data);
      double V = 0;
      for (std::size_t b = 0; b < model.bodies.size(); ++b) {
        const Body& body = model.bodies[b];
        V -= model.gravity_W.dot(body.mass * data.p_WB[b] + data.R_WB[b] * body.h);
      }
      return V;
    };
    for (int k = 0; k < Samples(20); ++k) {
      const State s = RandomState(model, rng);
      Eigen::VectorXd fd(model.nv);
      for (int i = 0; i < model.nv; ++i) {
        Eigen::VectorXd q_plus = s.q, q_minus = s.q;
        q_plus(i) += kFdStep;
        q_minus(i) -= kFdStep;
        fd(i) = (potential(q_plus) - potential(q_minus)) / (2 * kFdStep);
      }
      CalcForwardKinematics(model, s.q, data);
      CalcGravity(model, data);
      EXPECT_LT(RelError(data.gravity, fd), kFdTol) << name;
    }
  }
}

TEST(RobotDynamics, RejectsBadInput) {
  const RobotModel model = LoadRobot("arm7");
  RobotData data = MakeData(model);
  EXPECT_THROW(CalcForwardKinematics(model, Eigen::VectorXd::Zero(6), data), std::invalid_argument);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(3) = std::nan("");
  EXPECT_THROW(CalcForwardKinematics(model, q, data), std::invalid_argument);
  CalcForwardKinematics(model, Eigen::VectorXd::Zero(7), data);
  EXPECT_THROW(CalcBias(model, data, Eigen::VectorXd::Zero(8)), std::invalid_argument);
  Jacobian J;
  EXPECT_THROW(CalcJacobian(model, data, 99, Eigen::Vector3d::Zero(), J), std::invalid_argument);
  EXPECT_THROW(model.FindFrame("link9"), std::invalid_argument);
  const RobotModel free = LoadRobot("free");
  RobotData free_data = MakeData(free);
  Eigen::VectorXd q_free = Eigen::VectorXd::Zero(7);
  q_free(3) = 0.9;  // not a unit quaternion
  EXPECT_THROW(CalcForwardKinematics(free, q_free, free_data), std::invalid_argument);
}

TEST(RobotDynamics, PlanarModelsAreDetected) {
  EXPECT_TRUE(LoadRobot("planar3r").planar);
  EXPECT_TRUE(LoadRobot("free2d").planar);
  EXPECT_FALSE(LoadRobot("puma560").planar);
  EXPECT_FALSE(LoadRobot("free").planar);
  EXPECT_EQ(LoadRobot("planar3r").gravity_W, Eigen::Vector3d(0, -9.81, 0));
  EXPECT_EQ(LoadRobot("arm7").gravity_W, Eigen::Vector3d(0, 0, -9.81));
}

}  // namespace
}  // namespace finemotion::control
