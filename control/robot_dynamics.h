#pragma once
// Rigid-body algorithms on a RobotModel, as free functions writing into a RobotData
// (Pinocchio's split): forward kinematics, basic Jacobians and J̇0 q̇ at any point of any
// link, the joint-space mass matrix A(q) (CRBA), Coriolis and centrifugal forces b(q, q̇)
// and gravity forces g(q) (RNEA, composite inertias) and inverse dynamics (RNEA):
//
//   A(q) q̈ + b(q, q̇) + g(q) = Γ
//
// Everything is in the world frame W unless named otherwise; generalized forces Γ are joint
// torques (N m) and forces (N); for the free body Γ = (f, τ_B) is the force and the moment
// about the body origin B, in W, dual to v = (v_WB, ω_WB) in W.
//
// No call allocates: every buffer is in RobotData (fixed maximum sizes, kMaxDof). Calls
// that take q, q̇ or q̈ check sizes and finiteness and throw std::invalid_argument; calls
// that read the kinematics demand that CalcForwardKinematics ran on this Data before.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "control/robot_model.h"

namespace finemotion::control {

struct RobotData {
  int nv = 0;
  // Filled by CalcForwardKinematics, one entry per body:
  std::array<Eigen::Matrix3d, kMaxDof> R_PB;  // body B in its parent body P (or W)
  std::array<Eigen::Vector3d, kMaxDof> p_PB;
  std::array<Eigen::Matrix3d, kMaxDof> R_WB;  // body B in W
  std::array<Eigen::Vector3d, kMaxDof> p_WB;
  bool has_kinematics = false;  // CalcForwardKinematics ran
  // Scratch of the recursions (body frames): spatial velocity, acceleration, force.
  std::array<Vector6, kMaxDof> v_B;
  std::array<Vector6, kMaxDof> a_B;
  std::array<Vector6, kMaxDof> f_B;
  // Composite inertias about each B's origin, in B (CalcMassMatrix, CalcGravity).
  std::array<double, kMaxDof> composite_mass;
  std::array<Eigen::Vector3d, kMaxDof> composite_h;
  std::array<Eigen::Matrix3d, kMaxDof> composite_I;
  // Scratch of CalcJointSpaceModel's world-frame passes (spatial vectors at W's origin, in
  // W): motion subspaces, velocities, velocity-product accelerations (v̇ = 0, no gravity),
  // RNEA forces and composite inertias. world_v is the q̇ they were computed with: while
  // has_world_motion holds, CalcPointKinematics reads J̇0 q̇ from a_W for that same q̇.
  std::array<Vector6, kMaxDof> S_W;
  std::array<Vector6, kMaxDof> v_W;
  std::array<Vector6, kMaxDof> a_W;
  std::array<Vector6, kMaxDof> f_W;
  // Composite inertias about W's origin as scalars: m, h = m c (x y z), I (xx yy zz xy xz yz).
  std::array<std::array<double, 10>, kMaxDof> composite_W;
  VectorX world_v;
  bool has_world_motion = false;
  MatrixX mass_matrix;  // nv × nv, A(q): CalcMassMatrix
  VectorX bias;         // nv, b(q, q̇) without gravity: CalcBias
  VectorX gravity;      // nv, g(q): CalcGravity
  VectorX tau;          // nv, Γ: CalcInverseDynamics
};

// Buffers sized for `model` (the only allocation-free-path setup; call once).
RobotData MakeData(const RobotModel& model);

// X_WB of every body into data (and X_WL through CalcLinkPose). q has model.nq values; for
// the free body (p_WB, quaternion w x y z) whose norm must be 1 within 1e-9.
void CalcForwardKinematics(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                           RobotData& data);

// X_WL of link frame `frame` (after CalcForwardKinematics).
Eigen::Isometry3d CalcLinkPose(const RobotModel& model, const RobotData& data, int frame);

// J0 at point P, given in link frame L (p_LP), expressed in W: (v_WP, ω_WB) = J0 v, rows
// (v, ω), nv columns (after CalcForwardKinematics).
void CalcJacobian(const RobotModel& model, const RobotData& data, int frame,
                  const Eigen::Vector3d& p_LP, Jacobian& J);

// J̇0 v at the same point: (a_WP, α_WB) when v̇ = 0, i.e. the velocity-product part of the
// point's acceleration (after CalcForwardKinematics).
Vector6 CalcJacobianDotTimesV(const RobotModel& model, RobotData& data, int frame,
                              const Eigen::Vector3d& p_LP,
                              const Eigen::Ref<const Eigen::VectorXd>& v);

// J0, J̇0 v and P in W in one pass (what a controller needs each step; the same results as
// CalcJacobian, CalcJacobianDotTimesV and CalcLinkPose(…) * p_LP).
void CalcPointKinematics(const RobotModel& model, const RobotData& data, int frame,
                         const Eigen::Vector3d& p_LP, const Eigen::Ref<const Eigen::VectorXd>& v,
                         Jacobian& J, Vector6& jdot_v, Eigen::Vector3d& p_WP);

// A(q) into data.mass_matrix (CRBA; after CalcForwardKinematics).
void CalcMassMatrix(const RobotModel& model, RobotData& data);
// b(q, v) into data.bias: RNEA with v̇ = 0 and no gravity (after CalcForwardKinematics).
void CalcBias(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& v);
// g(q) into data.gravity, from the composite first moments (after CalcForwardKinematics).
void CalcGravity(const RobotModel& model, RobotData& data);
// Γ = A v̇ + b + g into data.tau: RNEA (after CalcForwardKinematics).
void CalcInverseDynamics(const RobotModel& model, RobotData& data,
                         const Eigen::Ref<const Eigen::VectorXd>& v,
                         const Eigen::Ref<const Eigen::VectorXd>& vdot);

// The whole joint-space model in one call, sharing the passes: kinematics, A (whose
// composite inertias also give g), b. Same results as the separate calls.
void CalcJointSpaceModel(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& v, RobotData& data);

// q ⊕ v dt: q + v dt for a tree; for the free body p += v_WB dt and R ← exp([ω]× dt) R.
// Allocates nothing; q_next has nq values.
void IntegrateConfiguration(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
                            Eigen::Ref<Eigen::VectorXd> q_next);

}  // namespace finemotion::control
