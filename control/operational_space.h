#pragma once
// The operational-space model at a point of the controlled link (paper §2.2.1, eqs. 5–10,
// Khatib 1987), from the joint-space model of control/robot_dynamics.h:
//
//   Λ0 = (J0 A⁻¹ J0ᵀ)⁻¹,  μ0 = J̄ᵀ b − Λ0 J̇0 q̇,  p0 = J̄ᵀ g,  J̄ = A⁻¹ J0ᵀ Λ0
//
// J̄ is the dynamically consistent inverse of J0 (equal to J0⁻¹ when J0 is square, so that
// μ0 = J0⁻ᵀ b − Λ0 J̇0 q̇ and p0 = J0⁻ᵀ g as in eqs. 9–10). The rows are the task space of
// the model: (v, ω) for a spatial model (6), (vx, vy, ωz) for a planar one (3, see
// RobotModel::TaskDimension). Everything is in W; wrenches are (force, moment about the
// point), dual to (v, ω).
//
// CalcOperationalSpaceModel does the one dynamics-dependent evaluation at a point W of the
// link; MoveReferencePoint then gives the model at any other point O of the same link by
// eqs. 17–18 (J = M J_w, Λ = M⁻ᵀ Λ_w M⁻¹, and the matching μ, p) without touching A, b, g
// again. No call allocates: every buffer is fixed-size (6 × 6, 6 × kMaxDof, kMaxDof²).

#include <Eigen/Core>
#include <string>

#include "control/robot_dynamics.h"
#include "control/robot_model.h"

namespace finemotion::control {

// Task-space vectors and matrices: 3 or 6 rows, fixed maximum storage.
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using TaskJacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxDof>;
// nv × task-dimension matrices (Y = L⁻¹ J0ᵀ).
using JointTaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, 6>;

// Regularisation of Λ0 near singularities. J0 A⁻¹ J0ᵀ mixes units (1/kg on the linear rows,
// 1/(kg m²) on the angular ones), so its conditioning is judged on the Jacobi-scaled
// C = D (J0 A⁻¹ J0ᵀ) D, D = diag(J0 A⁻¹ J0ᵀ)^(−1/2), which has a unit diagonal and is the
// same in any units. Its Cholesky factorisation C = R Rᵀ gives pivots d_i = R_ii² in (0, 1],
// each at least the smallest eigenvalue of C; when the smallest pivot d falls below
// `pivot_threshold` the model is reported near-singular and Λ0 becomes the damped inverse
// D (C + δ² I)⁻¹ D with δ² = max_damping (1 − d / pivot_threshold)²: exact above the
// threshold, continuous across it, bounded (by max_damping⁻¹ in scaled units) at and
// beyond a singularity, never NaN.
//
// Defaults: d = 1e-6 is a scaled Jacobian whose smallest singular value is about 1e-3 of
// its largest (at random PUMA 560 states the median d is 3e-3, 10 % are below 2e-5; arm7's
// median is 0.17). max_damping = pivot_threshold makes the damped Λ at a singularity about
// as large as the exact Λ at the threshold, so Λ never grows past what it was there.
struct OperationalSpaceOptions {
  double pivot_threshold = 1e-6;  // on d (dimensionless)
  double max_damping = 1e-6;      // δ² at d = 0 (dimensionless)
  bool IsValid(std::string* why) const;
};

enum class OperationalSpaceStatus {
  kOk,
  kNearSingular,        // Λ0 regularised (see OperationalSpaceOptions)
  kMassMatrixSingular,  // A is not positive definite: nothing below is usable (zeros)
};

struct OperationalSpaceModel {
  int dim = 0;  // task dimension, 3 or 6
  int nv = 0;   // joint velocities
  OperationalSpaceStatus status = OperationalSpaceStatus::kOk;
  double min_pivot = 0;  // d above: 1 for a decoupled task, 0 at a singularity
  Eigen::Vector3d p_WP = Eigen::Vector3d::Zero();  // the point the model is at, in W (m)
  TaskJacobian J;                                  // dim × nv: J0 at the point, task rows
  TaskVector twist;                                // dim: J0 q̇, (v_WP, ω) in task rows
  TaskVector jdot_v;                               // dim: J̇0 q̇
  TaskMatrix lambda;  // dim × dim: Λ0 (regularised when kNearSingular)
  TaskVector mu;      // dim: μ0
  TaskVector p;       // dim: p0
  // For the null-space projection and for moving the point (filled by
  // CalcOperationalSpaceModel, carried along by MoveReferencePoint):
  // keep_factors = false skips them (a controller that never projects through L saves the
  // stores); ProjectToNullSpace then refuses the model.
  bool keep_factors = true;
  MatrixX L;          // nv × nv: Cholesky factor of A (lower), A = L Lᵀ
  JointTaskMatrix Y;  // nv × dim: L⁻¹ J0ᵀ
  // form_lambda = false is for a caller that needs Λ0 only times vectors (the control law,
  // HybridController::Step): lambda, mu and p are then not formed (they keep their old
  // values) and the model holds instead the factor the regularisation already computed,
  // C = U P Uᵀ of the scaled C (damped when kNearSingular), with Λ0 = D C⁻¹ D, and
  // J0 A⁻¹ (b + g) − J̇0 q̇, whose product with Λ0 is μ0 + p0. LambdaTimes applies Λ0: two
  // triangular solves instead of the explicit inverse and its products. MoveReferencePoint
  // and ProjectToNullSpace need the formed model.
  bool form_lambda = true;
  TaskMatrix lambda_factor;      // dim × dim: U's strict lower triangle, 1 / P on the diagonal
  TaskVector lambda_scale;       // dim: D's diagonal
  TaskVector bias_acceleration;  // dim: J0 A⁻¹ (b + g) − J̇0 q̇, minus ẍ at Γ = 0
};

// Buffers sized for `model` (call once, outside the real-time loop).
OperationalSpaceModel MakeOperationalSpaceModel(const RobotModel& model);

// The model at point P (p_LP in link frame `frame`), from the joint-space model in `data`
// (CalcJointSpaceModel ran with the same q and v). `v` is q̇. Throws std::invalid_argument
// for a bad frame, a non-finite point or a v of the wrong size.
void CalcOperationalSpaceModel(const RobotModel& model, const RobotData& data, int frame,
                               const Eigen::Vector3d& p_LP,
                               const Eigen::Ref<const Eigen::VectorXd>& v,
                               const OperationalSpaceOptions& options, OperationalSpaceModel& os);

// The same from a joint-space model computed elsewhere (another dynamics library, a
// robot's own controller): J0 and J̇0 q̇ at the point (6 rows, (v, ω), in W; the task rows
// are taken from them), the point in W, A (nv × nv, symmetric), b, g and q̇.
void CalcOperationalSpaceModel(const Jacobian& J0, const Vector6& jdot_v,
                               const Eigen::Vector3d& p_WP, const MatrixX& A, const VectorX& b,
                               const VectorX& g, const Eigen::Ref<const Eigen::VectorXd>& v,
                               const OperationalSpaceOptions& options, OperationalSpaceModel& os);

// Eqs. 17–18: the model at p_WO (a point of the same link, in W) from the model at the point
// where it was computed, with e = p_WO − p_WP and M = [[I, −[e]×], [0, I]]:
//   J = M J_w,  twist = M twist_w,  J̇ q̇ = M J̇_w q̇ + (ω × (ω × e), 0),
//   Λ = M⁻ᵀ Λ_w M⁻¹,  p = M⁻ᵀ p_w,  μ = M⁻ᵀ (μ_w − Λ_w (ω × (ω × e), 0))
// (M⁻ᵀ moves a wrench: (f, m) → (f, m − e × f)). Planar models use the rows (vx, vy, ωz) of
// the same formulas. `out` may alias `at_w`.
void MoveReferencePoint(const OperationalSpaceModel& at_w, const Eigen::Vector3d& p_WO,
                        OperationalSpaceModel& out);

// The null-space torque (I − J0ᵀ J̄ᵀ) Γ0 for the model's point: it produces no acceleration
// of the task coordinates (J0 A⁻¹ (I − J0ᵀ J̄ᵀ) = 0). Zero when nv equals the task dimension
// (the projector is zero then). Γ0 and the result have nv entries; they may alias.
void ProjectToNullSpace(const OperationalSpaceModel& os,
                        const Eigen::Ref<const Eigen::VectorXd>& tau0,
                        Eigen::Ref<Eigen::VectorXd> tau_null);

// Λ0 X for a model with form_lambda = false and M = dim rows (K right-hand sides at once:
// the solves of several vectors overlap; row-major X with K = 4 runs them in packets):
// D U⁻ᵀ P⁻¹ U⁻¹ D X, the same damped factor as the formed Λ0, so it equals lambda * X to
// rounding.
template <int M, int K, int Options>
Eigen::Matrix<double, M, K, Options> LambdaTimes(const OperationalSpaceModel& os,
                                                 const Eigen::Matrix<double, M, K, Options>& X) {
  const Eigen::Map<const Eigen::Matrix<double, M, M>> F(os.lambda_factor.data());
  const Eigen::Map<const Eigen::Matrix<double, M, 1>> d(os.lambda_scale.data());
  Eigen::Matrix<double, M, K, Options> Y = d.asDiagonal() * X;
  for (int i = 1; i < M; ++i) {  // U⁻¹ (unit lower)
    for (int k = 0; k < i; ++k) Y.row(i) -= F(i, k) * Y.row(k);
  }
  for (int i = 0; i < M; ++i) Y.row(i) *= F(i, i);  // P⁻¹
  for (int i = M - 2; i >= 0; --i) {                // U⁻ᵀ
    for (int k = i + 1; k < M; ++k) Y.row(i) -= F(k, i) * Y.row(k);
  }
  return d.asDiagonal() * Y;
}

// The task rows of a 6-row Jacobian or vector: all six, or (0, 1, 5) for a planar model.
void SelectTaskRows(int dim, const Jacobian& J6, TaskJacobian& J);
void SelectTaskRows(int dim, const Vector6& x6, TaskVector& x);

}  // namespace finemotion::control
