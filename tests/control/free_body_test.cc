// The free rigid body (spatial and planar) against the Newton-Euler closed forms, written
// here independently: with the centre of mass at the body origin the equations decouple,
// A = blkdiag(m 1, R I Rᵀ), b = (0, ω × (R I Rᵀ) ω), g = (−m g, 0); with an offset centre of
// mass the point-mass form of the translation, f = m (a_B + α × r + ω × (ω × r)).

#include <gtest/gtest.h>

#include <random>

#include "control/robot_dynamics.h"
#include "control/robot_loader.h"

namespace finemotion::control {
namespace {

constexpr double kClosedFormTol = 1e-12;  // a handful of products of O(1) numbers

Eigen::Matrix3d TestInertia() {
  Eigen::Matrix3d I;
  I << 0.02, 0.001, -0.002, 0.001, 0.03, 0.0005, -0.002, 0.0005, 0.025;
  return I;
}

TEST(FreeBody, DecoupledAtTheCentreOfMass) {
  MassProperties mass;
  mass.mass = 0.7;
  mass.inertia_com = TestInertia();
  const RobotModel model = MakeFreeBody(mass);
  ASSERT_EQ(model.nq, 7);
  ASSERT_EQ(model.nv, 6);
  RobotData data = MakeData(model);
  const Eigen::Quaterniond quat = Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized();
  Eigen::VectorXd q(7);
  q << 0.1, -0.2, 0.3, quat.w(), quat.x(), quat.y(), quat.z();
  Eigen::VectorXd v(6);
  v << 0.3, -0.1, 0.2, 1.1, -0.7, 0.4;
  CalcJointSpaceModel(model, q, v, data);
  const Eigen::Matrix3d R = quat.toRotationMatrix();
  const Eigen::Matrix3d I_W = R * TestInertia() * R.transpose();
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topLeftCorner<3, 3>() = 0.7 * Eigen::Matrix3d::Identity();
  A.bottomRightCorner<3, 3>() = I_W;
  EXPECT_LT((data.mass_matrix - A).cwiseAbs().maxCoeff(), kClosedFormTol);
  const Eigen::Vector3d w = v.tail<3>();
  EXPECT_LT(data.bias.head<3>().norm(), kClosedFormTol);
  EXPECT_LT((data.bias.tail<3>() - w.cross(I_W * w)).norm(), kClosedFormTol);
  EXPECT_LT((data.gravity.head<3>() - Eigen::Vector3d(0, 0, 0.7 * 9.81)).norm(), kClosedFormTol);
  EXPECT_LT(data.gravity.tail<3>().norm(), kClosedFormTol);
  // J0 at the body origin is the identity: the ideal-decoupling plant.
  Jacobian J;
  CalcJacobian(model, data, model.FindFrame("object"), Eigen::Vector3d::Zero(), J);
  EXPECT_LT((J - Jacobian::Identity(6, 6)).cwiseAbs().maxCoeff(), kClosedFormTol);
}

TEST(FreeBody, OffsetCentreOfMassFollowsNewtonEuler) {
  MassProperties mass;
  mass.mass = 1.3;
  mass.com = Eigen::Vector3d(0.02, -0.01, 0.05);
  mass.inertia_com = TestInertia();
  const RobotModel model = MakeFreeBody(mass);
  RobotData data = MakeData(model);
  const Eigen::Quaterniond quat = Eigen::Quaterniond(0.3, -0.5, 0.4, 0.7).normalized();
  Eigen::VectorXd q(7);
  q << 0.5, 0.1, -0.2, quat.w(), quat.x(), quat.y(), quat.z();
  Eigen::VectorXd v(6), vdot(6);
  v << -0.2, 0.4, 0.1, 0.8, 1.2, -0.5;
  vdot << 0.3, -0.6, 1.0, -0.4, 0.9, 0.2;
  CalcForwardKinematics(model, q, data);
  CalcInverseDynamics(model, data, v, vdot);
  const Eigen::Matrix3d R = quat.toRotationMatrix();
  const Eigen::Vector3d r = R * mass.com;
  const Eigen::Matrix3d Ic_W = R * TestInertia() * R.transpose();
  const Eigen::Vector3d a_B = vdot.head<3>(), w = v.tail<3>(), alpha = vdot.tail<3>();
  const Eigen::Vector3d g(0, 0, -9.81);
  // Newton for the centre of mass, Euler about it, then the moment moved to B.
  const Eigen::Vector3d f = 1.3 * (a_B + alpha.cross(r) + w.cross(w.cross(r)) - g);
  const Eigen::Vector3d tau_c = Ic_W * alpha + w.cross(Ic_W * w);
  EXPECT_LT((data.tau.head<3>() - f).norm(), kClosedFormTol);
  EXPECT_LT((data.tau.tail<3>() - (tau_c + r.cross(f))).norm(), kClosedFormTol);
}

TEST(FreeBody, PlanarFreeBodyIsMassAndInertiaAboutZ) {
  MassProperties mass;
  mass.mass = 0.4;
  mass.inertia_com = TestInertia();
  const RobotModel model = MakeFreeBody2d(mass);
  ASSERT_EQ(model.nv, 3);
  RobotData data = MakeData(model);
  const Eigen::Vector3d q(0.2, -0.1, 0.7), v(0.5, -0.3, 2.0);
  CalcJointSpaceModel(model, q, v, data);
  EXPECT_LT((data.mass_matrix - Eigen::Vector3d(0.4, 0.4, 0.025).asDiagonal().toDenseMatrix())
                .cwiseAbs()
                .maxCoeff(),
            kClosedFormTol);
  EXPECT_LT(data.bias.norm(), kClosedFormTol);
  EXPECT_LT((data.gravity - Eigen::Vector3d(0, 0.4 * 9.81, 0)).norm(), kClosedFormTol);
  Jacobian J;
  CalcJacobian(model, data, model.FindFrame("object"), Eigen::Vector3d::Zero(), J);
  // (vx, vy, ωz) = (ẋ, ẏ, θ̇) at the object origin.
  Eigen::Matrix<double, 6, 3> expected = Eigen::Matrix<double, 6, 3>::Zero();
  expected(0, 0) = expected(1, 1) = expected(5, 2) = 1;
  EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), kClosedFormTol);
}

TEST(FreeBody, RejectsANonPositiveMass) {
  MassProperties mass;
  EXPECT_THROW(MakeFreeBody(mass), std::invalid_argument);
  EXPECT_THROW(MakeFreeBody2d(mass), std::invalid_argument);
}

}  // namespace
}  // namespace finemotion::control
