#include "control/operational_space.h"

// Speed (DESIGN.md: the whole control step under 1 µs on arm7): A is factored once by a
// Cholesky written for n ≤ kMaxDof, and every product with A⁻¹ goes through one forward
// substitution Z = L⁻¹ [J0ᵀ b g] (nv × (m + 2)): then J0 A⁻¹ J0ᵀ = YᵀY, J0 A⁻¹ b = Yᵀ L⁻¹ b
// and J0 A⁻¹ g = Yᵀ L⁻¹ g all come from the one Gram matrix ZᵀZ. The m × m work (m = 3 or
// 6) is templated on m, so it runs on fixed-size, unrolled Eigen matrices.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "geometry/demand.h"

namespace finemotion::control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// A pivot of A's Cholesky below this fraction of A's largest diagonal means A is not
// positive definite to working precision (a massless chain end, a broken estimate): 1e-12 is
// a condition number no physical arm reaches and far above rounding (~1e-16).
constexpr double kMassPivotTol = 1e-12;
// A task row whose diagonal of J0 A⁻¹ J0ᵀ is below this fraction of the largest cannot move
// at all (a zero row of J0); its scale is capped so that D stays finite.
constexpr double kZeroRowTol = 1e-14;

template <int M>
using Mat = Eigen::Matrix<double, M, M>;
template <int M>
using Vec = Eigen::Matrix<double, M, 1>;

// Cholesky C = R Rᵀ (R lower) of a symmetric M × M matrix; returns the smallest pivot R_ii²
// (0 when C is not positive definite, R then unusable).
template <int M>
double CholeskyPivots(const Mat<M>& C, Mat<M>& R) {
  R.setZero();
  double min_pivot = 1e300;
  for (int j = 0; j < M; ++j) {
    double d = C(j, j);
    for (int k = 0; k < j; ++k) d -= R(j, k) * R(j, k);
    if (!(d > 0)) return 0;
    min_pivot = std::min(min_pivot, d);
    const double r = std::sqrt(d);
    R(j, j) = r;
    const double inv = 1 / r;
    for (int i = j + 1; i < M; ++i) {
      double s = C(i, j);
      for (int k = 0; k < j; ++k) s -= R(i, k) * R(j, k);
      R(i, j) = s * inv;
    }
  }
  return min_pivot;
}

// C⁻¹ from C = R Rᵀ: X = R⁻¹ (lower), C⁻¹ = Xᵀ X.
template <int M>
void InverseFromCholesky(const Mat<M>& R, Mat<M>& C_inv) {
  Vec<M> inv_diag;
  for (int i = 0; i < M; ++i) inv_diag(i) = 1 / R(i, i);  // M divisions, not M²/2
  Mat<M> X = Mat<M>::Zero();
  for (int j = 0; j < M; ++j) {
    X(j, j) = inv_diag(j);
    for (int i = j + 1; i < M; ++i) {
      double s = 0;
      for (int k = j; k < i; ++k) s -= R(i, k) * X(k, j);
      X(i, j) = s * inv_diag(i);
    }
  }
  // C⁻¹(i, j) = Σ_{k ≥ max(i, j)} X(k, i) X(k, j), one triangle then mirrored. (A
  // triangularView product here would run Eigen's blocked GEMM kernel, slower at M ≤ 6.)
  for (int j = 0; j < M; ++j) {
    for (int i = j; i < M; ++i) {
      double s = 0;
      for (int k = i; k < M; ++k) s += X(k, i) * X(k, j);
      C_inv(i, j) = s;
      C_inv(j, i) = s;
    }
  }
}

// In place: A (n × n, lower part read) → L, A = L Lᵀ. False when A is not positive definite.
bool FactorMassMatrix(const MatrixX& A, MatrixX& L) {
  const int n = static_cast<int>(A.rows());
  L.resize(n, n);
  L.setZero();
  const double scale = A.diagonal().cwiseAbs().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale)) return false;
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > kMassPivotTol * scale)) return false;
    const double r = std::sqrt(d);
    L(j, j) = r;
    const double inv = 1 / r;
    for (int i = j + 1; i < n; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s * inv;
    }
  }
  return true;
}

template <int M>
void CalcTaskModel(const VectorX& b, const VectorX& g, const Eigen::Ref<const Eigen::VectorXd>& v,
                   const OperationalSpaceOptions& options, OperationalSpaceModel& os) {
  const int n = os.nv;
  // Z = L⁻¹ [J0ᵀ  b  g], by forward substitution, row by row (rows are short: M + 2).
  // Z is kMaxDof rows with zeros below n, so that the Gram matrix below is a product of
  // fixed sizes (unrolled and vectorised; a dynamic depth makes Eigen loop per entry).
  Eigen::Matrix<double, kMaxDof, M + 2, Eigen::RowMajor> Z =
      Eigen::Matrix<double, kMaxDof, M + 2, Eigen::RowMajor>::Zero();
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix<double, 1, M + 2> row;
    row.template head<M>() = os.J.col(i).transpose();
    row(M) = b(i);
    row(M + 1) = g(i);
    for (int k = 0; k < i; ++k) row -= os.L(i, k) * Z.row(k);
    Z.row(i) = row / os.L(i, i);
  }
  // Coefficient-based product: the depth kMaxDof is far too small for a blocked GEMM.
  const Eigen::Matrix<double, M + 2, M + 2> G = Z.transpose().lazyProduct(Z);
  const Mat<M> lambda_inv = G.template topLeftCorner<M, M>();
  const Vec<M> ja_b = G.template block<M, 1>(0, M);      // J0 A⁻¹ b
  const Vec<M> ja_g = G.template block<M, 1>(0, M + 1);  // J0 A⁻¹ g
  os.Y = Z.topRows(n).template leftCols<M>();

  // Jacobi scaling: C = D Λ⁻¹ D with a unit diagonal.
  const double max_diag = lambda_inv.diagonal().maxCoeff();
  Mat<M> lambda = Mat<M>::Zero();
  if (!(max_diag > 0)) {  // the point does not move (a link fixed to the base)
    os.status = OperationalSpaceStatus::kNearSingular;
    os.min_pivot = 0;
  } else {
    Vec<M> d;
    for (int i = 0; i < M; ++i)
      d(i) = 1 / std::sqrt(std::max(lambda_inv(i, i), kZeroRowTol * max_diag));
    const Mat<M> C = d.asDiagonal() * lambda_inv * d.asDiagonal();
    Mat<M> R;
    const double pivot = CholeskyPivots<M>(C, R);
    os.min_pivot = pivot;
    Mat<M> C_inv;
    if (pivot >= options.pivot_threshold) {
      os.status = OperationalSpaceStatus::kOk;
      InverseFromCholesky<M>(R, C_inv);
    } else {
      os.status = OperationalSpaceStatus::kNearSingular;
      const double w = 1 - pivot / options.pivot_threshold;
      Mat<M> damped = C;
      damped.diagonal().array() += options.max_damping * w * w;
      // C is positive semi-definite and δ² > 0 (w > 0 here), so this factorisation succeeds.
      const double damped_pivot = CholeskyPivots<M>(damped, R);
      FM_DEMAND(damped_pivot > 0, "damped task-space matrix must be positive definite");
      InverseFromCholesky<M>(R, C_inv);
    }
    lambda = d.asDiagonal() * C_inv * d.asDiagonal();
  }
  const Vec<M> jdot_v = os.jdot_v;
  os.lambda = lambda;
  os.mu = lambda * (ja_b - jdot_v);
  os.p = lambda * ja_g;
  os.twist.noalias() = os.J.lazyProduct(v);
}

void ZeroOutputs(OperationalSpaceModel& os) {
  os.lambda.setZero(os.dim, os.dim);
  os.mu.setZero(os.dim);
  os.p.setZero(os.dim);
  os.Y.setZero(os.nv, os.dim);
  os.min_pivot = 0;
}

}  // namespace

bool OperationalSpaceOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(pivot_threshold > 0 && pivot_threshold < 1)) {
    return fail("pivot_threshold must be in (0, 1), got " + std::to_string(pivot_threshold));
  }
  if (!(max_damping > 0 && std::isfinite(max_damping))) {
    return fail("max_damping must be positive and finite, got " + std::to_string(max_damping));
  }
  return true;
}

void SelectTaskRows(int dim, const Jacobian& J6, TaskJacobian& J) {
  const int n = static_cast<int>(J6.cols());
  J.resize(dim, n);
  if (dim == 6) {
    J = J6;
  } else {
    J.row(0) = J6.row(0);
    J.row(1) = J6.row(1);
    J.row(2) = J6.row(5);
  }
}

void SelectTaskRows(int dim, const Vector6& x6, TaskVector& x) {
  x.resize(dim);
  if (dim == 6) {
    x = x6;
  } else {
    x << x6(0), x6(1), x6(5);
  }
}

OperationalSpaceModel MakeOperationalSpaceModel(const RobotModel& model) {
  OperationalSpaceModel os;
  os.dim = model.TaskDimension();
  os.nv = model.nv;
  os.J.setZero(os.dim, os.nv);
  os.twist.setZero(os.dim);
  os.jdot_v.setZero(os.dim);
  os.lambda.setZero(os.dim, os.dim);
  os.mu.setZero(os.dim);
  os.p.setZero(os.dim);
  os.L.setZero(os.nv, os.nv);
  os.Y.setZero(os.nv, os.dim);
  return os;
}

void CalcOperationalSpaceModel(const RobotModel& model, RobotData& data, int frame,
                               const Eigen::Vector3d& p_LP,
                               const Eigen::Ref<const Eigen::VectorXd>& v,
                               const OperationalSpaceOptions& options, OperationalSpaceModel& os) {
  FM_DEMAND(os.nv == model.nv && os.dim == model.TaskDimension(),
            "OperationalSpaceModel was made for another model");
  FM_DEMAND(data.nv == model.nv, "RobotData was made for another model");
  Jacobian J6;
  Vector6 jdot_v6;
  Eigen::Vector3d p_WP;
  CalcPointKinematics(model, data, frame, p_LP, v, J6, jdot_v6, p_WP);  // checks its arguments
  CalcOperationalSpaceModel(J6, jdot_v6, p_WP, data.mass_matrix, data.bias, data.gravity, v,
                            options, os);
}

void CalcOperationalSpaceModel(const Jacobian& J0, const Vector6& jdot_v,
                               const Eigen::Vector3d& p_WP, const MatrixX& A, const VectorX& b,
                               const VectorX& g, const Eigen::Ref<const Eigen::VectorXd>& v,
                               const OperationalSpaceOptions& options, OperationalSpaceModel& os) {
  FM_DEMAND(J0.cols() == os.nv && A.rows() == os.nv && A.cols() == os.nv && b.size() == os.nv &&
                g.size() == os.nv && v.size() == os.nv,
            "CalcOperationalSpaceModel: sizes do not match the OperationalSpaceModel");
  SelectTaskRows(os.dim, J0, os.J);
  SelectTaskRows(os.dim, jdot_v, os.jdot_v);
  os.p_WP = p_WP;
  if (!FactorMassMatrix(A, os.L)) {
    os.status = OperationalSpaceStatus::kMassMatrixSingular;
    ZeroOutputs(os);
    os.twist.noalias() = os.J.lazyProduct(v);
    return;
  }
  if (os.dim == 6) {
    CalcTaskModel<6>(b, g, v, options, os);
  } else {
    CalcTaskModel<3>(b, g, v, options, os);
  }
}

void MoveReferencePoint(const OperationalSpaceModel& at_w, const Eigen::Vector3d& p_WO,
                        OperationalSpaceModel& out) {
  FM_DEMAND(p_WO.allFinite(), "MoveReferencePoint: non-finite point");
  const Vector3d e = p_WO - at_w.p_WP;
  if (&out != &at_w) out = at_w;
  out.p_WP = p_WO;
  if (at_w.dim == 6) {
    // M J_w: the linear rows gain −[e]× times the angular rows, i.e. v_O = v_W + ω × e.
    const Vector3d w = at_w.twist.tail<3>();
    const int n = at_w.nv;
    for (int j = 0; j < n; ++j) {
      const Vector3d wj = at_w.J.block<3, 1>(3, j);
      out.J.block<3, 1>(0, j) += wj.cross(e);
    }
    out.twist.head<3>() += w.cross(e);
    const Vector3d wwe = w.cross(w.cross(e));
    const Vector3d alpha = at_w.jdot_v.tail<3>();
    out.jdot_v.head<3>() += alpha.cross(e) + wwe;
    // Λ = M⁻ᵀ Λ_w M⁻¹ with M⁻¹ = [[I, [e]×], [0, I]] and M⁻ᵀ = [[I, 0], [−[e]×, I]].
    Matrix3d E;
    E << 0, -e.z(), e.y(), e.z(), 0, -e.x(), -e.y(), e.x(), 0;
    const Matrix6& Lw = at_w.lambda;
    const Matrix3d Lvv = Lw.topLeftCorner<3, 3>();
    const Matrix3d Lvw = Lw.topRightCorner<3, 3>();
    const Matrix3d Lww = Lw.bottomRightCorner<3, 3>();
    // Λ_w M⁻¹ = [[Lvv, Lvv E + Lvw], [Lwv, Lwv E + Lww]]; then M⁻ᵀ (·): the bottom rows
    // gain −E times the top rows.
    const Matrix3d top_right = Lvv * E + Lvw;
    const Matrix3d bottom_right = Lvw.transpose() * E + Lww;
    Matrix6 lambda;
    lambda.topLeftCorner<3, 3>() = Lvv;
    lambda.topRightCorner<3, 3>() = top_right;
    lambda.bottomLeftCorner<3, 3>() = Lvw.transpose() - E * Lvv;
    lambda.bottomRightCorner<3, 3>() = bottom_right - E * top_right;
    out.lambda = lambda;
    // μ = M⁻ᵀ (μ_w − Λ_w (ω × (ω × e), 0)), p = M⁻ᵀ p_w.
    Vector6 mu = at_w.mu;
    mu.head<3>() -= Lvv * wwe;
    mu.tail<3>() -= Lvw.transpose() * wwe;
    mu.tail<3>() -= e.cross(Vector3d(mu.head<3>()));
    out.mu = mu;
    Vector6 p = at_w.p;
    p.tail<3>() -= e.cross(Vector3d(p.head<3>()));
    out.p = p;
    // Y = L⁻¹ Jᵀ = Y_w Mᵀ: the linear columns gain the angular columns times [e]×ᵀ.
    for (int i = 0; i < n; ++i) {
      const Vector3d yw = at_w.Y.block<1, 3>(i, 3).transpose();
      out.Y.block<1, 3>(i, 0) += yw.cross(e).transpose();
    }
    return;
  }
  // Planar (vx, vy, ωz): v_O = v_W + ωz ẑ × e, so M = [[1, 0, −e_y], [0, 1, e_x], [0, 0, 1]].
  const double ex = e.x(), ey = e.y();
  const int n = at_w.nv;
  for (int j = 0; j < n; ++j) {
    out.J(0, j) -= ey * at_w.J(2, j);
    out.J(1, j) += ex * at_w.J(2, j);
    out.Y(j, 0) -= ey * at_w.Y(j, 2);
    out.Y(j, 1) += ex * at_w.Y(j, 2);
  }
  const double wz = at_w.twist(2);
  out.twist(0) -= ey * wz;
  out.twist(1) += ex * wz;
  const double az = at_w.jdot_v(2);
  out.jdot_v(0) += -ey * az - wz * wz * ex;
  out.jdot_v(1) += ex * az - wz * wz * ey;
  Matrix3d M_inv;
  M_inv << 1, 0, ey, 0, 1, -ex, 0, 0, 1;
  const Matrix3d Lw = at_w.lambda;
  out.lambda = M_inv.transpose() * Lw * M_inv;
  const Eigen::Vector3d centripetal(-wz * wz * ex, -wz * wz * ey, 0);
  const Eigen::Vector3d mu_w = at_w.mu;
  const Eigen::Vector3d p_w = at_w.p;
  out.mu = M_inv.transpose() * (mu_w - Lw * centripetal);
  out.p = M_inv.transpose() * p_w;
}

void ProjectToNullSpace(const OperationalSpaceModel& os,
                        const Eigen::Ref<const Eigen::VectorXd>& tau0,
                        Eigen::Ref<Eigen::VectorXd> tau_null) {
  FM_DEMAND(tau0.size() == os.nv && tau_null.size() == os.nv,
            "ProjectToNullSpace: torques must have nv entries");
  const int n = os.nv;
  // J̄ᵀ Γ0 = Λ J0 A⁻¹ Γ0 = Λ Yᵀ (L⁻¹ Γ0).
  VectorX z(n);
  for (int i = 0; i < n; ++i) {
    double s = tau0(i);
    for (int k = 0; k < i; ++k) s -= os.L(i, k) * z(k);
    z(i) = s / os.L(i, i);
  }
  // Coefficient-based products: at these sizes Eigen's GEMV kernel costs more than the sums.
  const TaskVector yz = os.Y.transpose().lazyProduct(z);
  const TaskVector task = os.lambda.lazyProduct(yz);
  VectorX result = tau0;
  result.noalias() -= os.J.transpose().lazyProduct(task);
  tau_null = result;
}

}  // namespace finemotion::control
