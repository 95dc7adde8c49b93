#pragma once
// The task specification of the hybrid controller (paper §2.1, eqs. 1–4; PHYSICS.md §1):
// the reference point O fixed to the moving object, the force frame R_f and the moment frame
// R_τ (rotations S_f, S_τ taking global vectors to frame vectors), the selection matrices
// Σ_f, Σ_τ (1 = position / orientation control, 0 = force / moment control) and the
// set-points p_D, θ_D, f_D, m_D. EvaluateTask turns one into the generalized selection
// matrices Ω, Ω̃ of eqs. 3–4 and the desired values at a time and object pose.
//
// O, S_f and S_τ may each be constant, a function of the object's pose or a function of
// time. They are *plain data rules* (an enum and a few numbers), not std::function: a rule
// is copied into the controller, evaluated in the real-time loop without allocation or
// indirection, and can be written to and read from a plan file (DESIGN.md "The plan file")
// exactly, which a closure could not.
//
// Frames (docs/control.md): W the world; L the controlled link of the robot, which is the
// object frame when the robot is the free object (and the frame the object is grasped in
// otherwise); O the reference point; the global frame R_0 has its origin at O and W's axes.
// Every vector below is in W unless its name says otherwise. Units SI.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace finemotion::control {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

// How a point of the object is chosen (the reference point O).
struct ReferencePointRule {
  enum class Kind {
    kObjectFixed,     // p_LO = p_LO0: a point of the object (the paper's default)
    kWorldFixed,      // the object point that is at p_WO0 now: p_LO = X_LW p_WO0 (pose-dependent)
    kMovingInObject,  // p_LO = p_LO0 + v_L (t − t0) for t in [t0, t0 + duration], held outside
  };
  Kind kind = Kind::kObjectFixed;
  Eigen::Vector3d p_LO0 = Eigen::Vector3d::Zero();  // kObjectFixed, kMovingInObject (m, in L)
  Eigen::Vector3d p_WO0 = Eigen::Vector3d::Zero();  // kWorldFixed (m, in W)
  Eigen::Vector3d v_L = Eigen::Vector3d::Zero();    // kMovingInObject (m/s, in L)
  double t0 = 0;                                    // s
  double duration = 0;                              // s, kMovingInObject; may be +inf
};

// How a force or moment frame F (origin O) is oriented; S = R_WFᵀ maps W vectors to F.
struct FrameRule {
  enum class Kind {
    kConstant,        // S = S0
    kObjectFixed,     // the frame turns with the object: R_WF = R_WL R_LF (pose-dependent)
    kRotatingInTime,  // R_WF = exp(axis_W rate (t − t0)) S0ᵀ for t ≥ t0 (S0 before t0)
  };
  Kind kind = Kind::kConstant;
  Eigen::Matrix3d S0 = Eigen::Matrix3d::Identity();    // kConstant, kRotatingInTime
  Eigen::Matrix3d R_LF = Eigen::Matrix3d::Identity();  // kObjectFixed
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();   // kRotatingInTime, unit
  double rate = 0;                                     // rad/s, kRotatingInTime
  double t0 = 0;                                       // s
};

// A 3-vector set-point as a function of time (position of O, force, moment, rotation vector).
struct VectorTrajectory {
  enum class Kind {
    kConstant,  // x = start
    kLinear,    // x = start + velocity (t − t0) for t in [t0, t0 + duration], held outside
    kMinimumJerk,  // start → end over [t0, t0 + duration], 10τ³ − 15τ⁴ + 6τ⁵ (zero velocity
                   // and acceleration at both ends)
  };
  Kind kind = Kind::kConstant;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // kLinear, per second
  Eigen::Vector3d end = Eigen::Vector3d::Zero();       // kMinimumJerk
  double t0 = 0;                                       // s
  double duration = 0;  // s: kLinear (may be +inf), kMinimumJerk (> 0)
};

struct VectorSample {
  Eigen::Vector3d value, rate, acceleration;
};

// The desired orientation of L: R_WLd(t) = exp([r(t)]×) R_WL_start, with r(t) a rotation
// vector in W along a fixed direction (so that ω_d = ṙ and α_d = r̈ exactly: instantaneous
// rotations, as eq. 15 needs). `rotation.start` must be zero.
struct OrientationTrajectory {
  Eigen::Matrix3d R_WL_start = Eigen::Matrix3d::Identity();
  VectorTrajectory rotation;
};

struct TaskSpecification {
  ReferencePointRule reference_point;  // O
  FrameRule force_frame;               // S_f
  FrameRule moment_frame;              // S_τ
  // Σ_f = diag(σx, σy, σz), Σ_τ = diag(σθ, σφ, σψ), in R_f and R_τ: each 0 or 1.
  Eigen::Vector3d sigma_f = Eigen::Vector3d::Ones();
  Eigen::Vector3d sigma_tau = Eigen::Vector3d::Ones();
  VectorTrajectory position;          // p_D: desired position of O in W (m)
  OrientationTrajectory orientation;  // θ_D: desired orientation of L
  VectorTrajectory force;             // f_D: force the object applies to its environment (N, W)
  VectorTrajectory moment;            // m_D: its moment about O (N m, W)
};

// Throws std::invalid_argument naming the field and the rule when `spec` is not usable: a
// non-finite number, a σ other than 0 or 1, a rotation that is not orthonormal (1e-9), a
// zero or non-unit axis, a minimum-jerk segment without a positive duration, an orientation
// trajectory whose rotation vector does not keep one direction. For a planar task
// (x, y, θz) the frames must keep W's z axis (turn about z only) and set-points must lie in
// the plane (zero z position rate, rotation about z only).
void ValidateTaskSpecification(const TaskSpecification& spec, bool planar);

// Everything the control law needs from the specification at time t and object pose X_WL.
struct TaskSetpoint {
  Eigen::Vector3d p_LO;     // O in L (m)
  Eigen::Vector3d p_WO;     // O in W (m)
  Eigen::Matrix3d S_f;      // W → R_f
  Eigen::Matrix3d S_tau;    // W → R_τ
  Matrix6 omega;            // Ω, eq. 3 (rows and columns v, ω)
  Matrix6 omega_tilde;      // Ω̃, eq. 4
  VectorSample position;    // p_D, ṗ_D, p̈_D of O
  Eigen::Matrix3d R_WLd;    // θ_D as a rotation
  Eigen::Vector3d w_d;      // desired angular velocity (rad/s, W)
  Eigen::Vector3d alpha_d;  // desired angular acceleration (rad/s², W)
  Eigen::Vector3d f_D;      // N, W
  Eigen::Vector3d m_D;      // N m about O, W
};

// Ω and Ω̃ (eqs. 3–4) from the frames and the selections (σ entries 0 or 1).
void CalcSelectionMatrices(const Eigen::Matrix3d& S_f, const Eigen::Matrix3d& S_tau,
                           const Eigen::Vector3d& sigma_f, const Eigen::Vector3d& sigma_tau,
                           Matrix6& omega, Matrix6& omega_tilde);

// The planar form (x, y, θz) of a spatial 6 × 6 operator whose frames keep z: rows and
// columns (0, 1, 5).
Eigen::Matrix3d PlanarBlock(const Matrix6& m);

VectorSample EvaluateTrajectory(const VectorTrajectory& trajectory, double t);
Eigen::Vector3d EvaluateReferencePoint(const ReferencePointRule& rule, double t,
                                       const Eigen::Isometry3d& X_WL);
Eigen::Matrix3d EvaluateFrame(const FrameRule& rule, double t, const Eigen::Matrix3d& R_WL);

// Evaluates every rule. No allocation; assumes a validated `spec` (the controller validates
// it once, when the task is set).
void EvaluateTask(const TaskSpecification& spec, double t, const Eigen::Isometry3d& X_WL,
                  TaskSetpoint& out);

}  // namespace finemotion::control
