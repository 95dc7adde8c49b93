// Task specification (eqs. 1–4): the generalized selection matrices are complementary
// orthogonal projectors for any frames and selections; the rules (constant, pose- and
// time-dependent) give what their definitions say; trajectories against finite differences
// and their end conditions; every validation rule names its field.

#include "control/task_specification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "tests/support/sample_scale.h"

namespace finemotion::control {
namespace {

using test_support::Samples;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Products of orthonormal matrices: a few ulps of O(1) numbers.
constexpr double kProjectorTol = 1e-13;
// Central differences of polynomials of degree ≤ 5 over [0, 2 s] with step 1e-5 s:
// truncation h² |x'''| ≈ 1e-9, rounding eps |x| / h ≈ 1e-11.
constexpr double kFdStep = 1e-5;
constexpr double kFdTol = 1e-7;

Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n01;
  return Eigen::Quaterniond(n01(rng), n01(rng), n01(rng), n01(rng)).normalized().toRotationMatrix();
}

TEST(TaskSpecification, SelectionMatricesAreComplementaryProjectors) {
  std::mt19937 rng(34);
  std::bernoulli_distribution coin(0.5);
  for (int k = 0; k < Samples(1000); ++k) {
    const Eigen::Matrix3d S_f = RandomRotation(rng), S_tau = RandomRotation(rng);
    Eigen::Vector3d sigma_f, sigma_tau;
    for (int i = 0; i < 3; ++i) {
      sigma_f(i) = coin(rng) ? 1 : 0;
      sigma_tau(i) = coin(rng) ? 1 : 0;
    }
    Matrix6 omega, omega_tilde;
    CalcSelectionMatrices(S_f, S_tau, sigma_f, sigma_tau, omega, omega_tilde);
    const Matrix6 I = Matrix6::Identity();
    EXPECT_LT((omega + omega_tilde - I).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_LT((omega * omega - omega).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_LT((omega_tilde * omega_tilde - omega_tilde).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_LT((omega * omega_tilde).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_LT((omega - omega.transpose()).cwiseAbs().maxCoeff(), kProjectorTol);
    // Rank = number of position-controlled axes; the blocks are Sᵀ Σ S as written in eq. 3.
    EXPECT_NEAR(omega.trace(), sigma_f.sum() + sigma_tau.sum(), kProjectorTol);
    const Eigen::Matrix3d block_f = S_f.transpose() * sigma_f.asDiagonal() * S_f;
    const Eigen::Matrix3d block_tau = S_tau.transpose() * sigma_tau.asDiagonal() * S_tau;
    EXPECT_LT((omega.topLeftCorner<3, 3>() - block_f).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_LT((omega.bottomRightCorner<3, 3>() - block_tau).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_LT((omega.topRightCorner<3, 3>()).cwiseAbs().maxCoeff(), kProjectorTol);
    // A force-controlled frame axis is in Ω̃'s range, a position-controlled one in Ω's.
    for (int i = 0; i < 3; ++i) {
      Vector6 axis = Vector6::Zero();
      axis.head<3>() = S_f.row(i).transpose();
      const Vector6 kept = (sigma_f(i) != 0 ? omega : omega_tilde) * axis;
      EXPECT_LT((kept - axis).norm(), kProjectorTol);
    }
  }
}

TEST(TaskSpecification, PlanarBlockOfAFrameAboutZIsAProjector) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int k = 0; k < Samples(100); ++k) {
    const Eigen::Matrix3d S_f =
        Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose();
    Matrix6 omega, omega_tilde;
    CalcSelectionMatrices(S_f, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 1),
                          Eigen::Vector3d(1, 1, 0), omega, omega_tilde);
    const Eigen::Matrix3d P = PlanarBlock(omega), Q = PlanarBlock(omega_tilde);
    EXPECT_LT((P + Q - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_LT((P * P - P).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_LT((P * Q).cwiseAbs().maxCoeff(), kProjectorTol);
    EXPECT_NEAR(P.trace(), 1.0, kProjectorTol);  // x position, θ moment
    EXPECT_NEAR(P(2, 2), 0.0, kProjectorTol);
  }
}

TEST(TaskSpecification, TrajectoriesMatchTheirDerivativesAndEnds) {
  VectorTrajectory mj;
  mj.kind = VectorTrajectory::Kind::kMinimumJerk;
  mj.start = Eigen::Vector3d(0.1, -0.2, 0.3);
  mj.end = Eigen::Vector3d(0.4, 0.0, -0.1);
  mj.t0 = 0.5;
  mj.duration = 1.2;
  VectorTrajectory lin;
  lin.kind = VectorTrajectory::Kind::kLinear;
  lin.start = Eigen::Vector3d(1, 2, 3);
  lin.velocity = Eigen::Vector3d(-0.1, 0.2, 0.05);
  lin.t0 = 0.2;
  lin.duration = 1.0;
  for (const VectorTrajectory& tr : {mj, lin}) {
    for (double t = 0.0; t <= 2.0; t += 0.0371) {
      const bool near_kink =
          std::abs(t - tr.t0) < 2 * kFdStep || std::abs(t - tr.t0 - tr.duration) < 2 * kFdStep;
      if (near_kink) continue;
      const VectorSample s = EvaluateTrajectory(tr, t);
      const VectorSample a = EvaluateTrajectory(tr, t - kFdStep);
      const VectorSample b = EvaluateTrajectory(tr, t + kFdStep);
      EXPECT_LT((s.rate - (b.value - a.value) / (2 * kFdStep)).norm(), kFdTol) << t;
      EXPECT_LT((s.acceleration - (b.rate - a.rate) / (2 * kFdStep)).norm(), kFdTol) << t;
    }
  }
  // Minimum jerk: rest at both ends, the midpoint halfway (the profile is symmetric).
  for (double t : {0.0, 0.5, 1.7, 3.0}) {
    const VectorSample s = EvaluateTrajectory(mj, t);
    EXPECT_LT(s.rate.norm(), kProjectorTol);
    EXPECT_LT(s.acceleration.norm(), kProjectorTol);
  }
  EXPECT_LT((EvaluateTrajectory(mj, 0.0).value - mj.start).norm(), kProjectorTol);
  EXPECT_LT((EvaluateTrajectory(mj, 1.7).value - mj.end).norm(), kProjectorTol);
  EXPECT_LT((EvaluateTrajectory(mj, 1.1).value - 0.5 * (mj.start + mj.end)).norm(), kProjectorTol);
  // Peak speed of 10τ³ − 15τ⁴ + 6τ⁵ is 15/8 |Δ| / T, at the midpoint.
  EXPECT_NEAR(EvaluateTrajectory(mj, 1.1).rate.norm(), 15.0 / 8 * (mj.end - mj.start).norm() / 1.2,
              1e-12);
  // Linear: held before t0 and after t0 + duration.
  EXPECT_LT((EvaluateTrajectory(lin, 0.0).value - lin.start).norm(), kProjectorTol);
  EXPECT_LT((EvaluateTrajectory(lin, 5.0).value - (lin.start + lin.velocity)).norm(), 1e-12);
  EXPECT_LT(EvaluateTrajectory(lin, 5.0).rate.norm(), kProjectorTol);
}

TEST(TaskSpecification, RulesFollowTheirDefinitions) {
  std::mt19937 rng(5);
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  X_WL.linear() = RandomRotation(rng);
  X_WL.translation() = Eigen::Vector3d(0.3, -0.1, 0.7);

  ReferencePointRule world;
  world.kind = ReferencePointRule::Kind::kWorldFixed;
  world.p_WO0 = Eigen::Vector3d(0.2, 0.2, 0.1);
  EXPECT_LT((X_WL * EvaluateReferencePoint(world, 3.0, X_WL) - world.p_WO0).norm(), 1e-14);

  ReferencePointRule moving;
  moving.kind = ReferencePointRule::Kind::kMovingInObject;
  moving.p_LO0 = Eigen::Vector3d(0, 0, 0.1);
  moving.v_L = Eigen::Vector3d(0.01, 0, 0);
  moving.t0 = 1;
  moving.duration = 2;
  EXPECT_LT((EvaluateReferencePoint(moving, 0.0, X_WL) - moving.p_LO0).norm(), 1e-15);
  EXPECT_LT((EvaluateReferencePoint(moving, 2.0, X_WL) - Eigen::Vector3d(0.01, 0, 0.1)).norm(),
            1e-15);
  EXPECT_LT((EvaluateReferencePoint(moving, 9.0, X_WL) - Eigen::Vector3d(0.02, 0, 0.1)).norm(),
            1e-15);

  FrameRule object;
  object.kind = FrameRule::Kind::kObjectFixed;
  object.R_LF = RandomRotation(rng);
  const Eigen::Matrix3d S = EvaluateFrame(object, 0.0, X_WL.linear());
  // S maps the frame's axes, seen in W, to the unit vectors.
  const Eigen::Matrix3d R_WF = X_WL.linear() * object.R_LF;
  EXPECT_LT((S * R_WF - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), kProjectorTol);

  FrameRule turning;
  turning.kind = FrameRule::Kind::kRotatingInTime;
  turning.rate = 0.5;
  turning.t0 = 1;
  const Eigen::Matrix3d S2 = EvaluateFrame(turning, 3.0, X_WL.linear());
  // After 2 s at 0.5 rad/s about z the frame's x axis points at 1 rad.
  EXPECT_LT((S2.row(0).transpose() - Eigen::Vector3d(std::cos(1.0), std::sin(1.0), 0)).norm(),
            kProjectorTol);

  // A whole task: Ω from the object-fixed force frame with σ_f = (1, 1, 0) leaves the frame's
  // z axis to force control.
  TaskSpecification spec;
  spec.force_frame = object;
  spec.sigma_f = Eigen::Vector3d(1, 1, 0);
  spec.orientation.rotation.kind = VectorTrajectory::Kind::kLinear;
  spec.orientation.rotation.velocity = Eigen::Vector3d(0, 0, 0.2);
  spec.orientation.rotation.duration = INFINITY;
  ValidateTaskSpecification(spec, false);
  TaskSetpoint sp;
  EvaluateTask(spec, 2.0, X_WL, sp);
  Vector6 z_f = Vector6::Zero();
  z_f.head<3>() = R_WF.col(2);
  EXPECT_LT((sp.omega_tilde * z_f - z_f).norm(), kProjectorTol);
  EXPECT_LT((sp.R_WLd - Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix())
                .cwiseAbs()
                .maxCoeff(),
            kProjectorTol);
  EXPECT_LT((sp.w_d - Eigen::Vector3d(0, 0, 0.2)).norm(), kProjectorTol);
}

void ExpectInvalid(const TaskSpecification& spec, bool planar, const std::string& field) {
  try {
    ValidateTaskSpecification(spec, planar);
    ADD_FAILURE() << "accepted; expected an error naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(TaskSpecification, InvalidSpecificationsNameTheirField) {
  TaskSpecification ok;
  ValidateTaskSpecification(ok, false);
  ValidateTaskSpecification(ok, true);
  TaskSpecification s = ok;
  s.sigma_f(1) = 0.5;
  ExpectInvalid(s, false, "sigma_f[1]");
  s = ok;
  s.force_frame.S0(0, 0) = 2;
  ExpectInvalid(s, false, "force_frame.S0");
  s = ok;
  s.moment_frame.S0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  ValidateTaskSpecification(s, false);
  ExpectInvalid(s, true, "moment_frame.S0");
  s = ok;
  s.position.kind = VectorTrajectory::Kind::kMinimumJerk;
  s.position.duration = 0;
  ExpectInvalid(s, false, "position.duration");
  s = ok;
  s.force.start(2) = NAN;
  ExpectInvalid(s, false, "force.start");
  s = ok;
  s.orientation.rotation.start = Eigen::Vector3d(0.1, 0, 0);
  ExpectInvalid(s, false, "orientation.rotation.start");
  s = ok;
  s.position.kind = VectorTrajectory::Kind::kLinear;
  s.position.velocity = Eigen::Vector3d(0, 0, 0.1);
  s.position.duration = 1;
  ValidateTaskSpecification(s, false);
  ExpectInvalid(s, true, "position");
  s = ok;
  s.force_frame.kind = FrameRule::Kind::kRotatingInTime;
  s.force_frame.axis_W = Eigen::Vector3d(1, 1, 0);
  ExpectInvalid(s, false, "force_frame.axis_W");
}

}  // namespace
}  // namespace finemotion::control
