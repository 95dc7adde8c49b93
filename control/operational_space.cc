#include "control/operational_space.h"

// Speed (DESIGN.md: the whole control step under 1 µs on arm7): A is factored once, as
// A = U D Uᵀ (LDLᵀ: no square root between one pivot and the next), and every product with
// A⁻¹ goes through one forward substitution Y = L⁻¹ [J0ᵀ b g] (nv × (m + 2), L = U D^½):
// then J0 A⁻¹ J0ᵀ = YᵀY, J0 A⁻¹ b and J0 A⁻¹ g all come from the one Gram matrix. The
// m × m work (m = 3 or 6) is templated on m, so it runs on fixed-size, unrolled Eigen
// matrices, and the task matrix is factored the same way (its pivots are then direct).

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "control/detail/unchecked_dynamics.h"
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

// LDLᵀ C = U D Uᵀ (U unit lower) of a symmetric M × M matrix, in place: W holds C's lower
// triangle on entry and U's strict lower triangle on return (its diagonal and upper part are
// left as they were). D's entries are the pivots, equal to the squared diagonal R_ii² of the
// Cholesky factor C = R Rᵀ, with no square root on the critical path. Right-looking: each
// pivot's rank-1 update of the trailing block is independent work, so only the pivots
// themselves form a chain (a row-by-row factorisation chains every dot product of a row).
// In place because a 6 × 6 copy is a `rep movs` here, slow for its size. Returns the
// smallest pivot (0 when C is not positive definite, W and inv_d then unusable).
template <int M, typename Matrix>
double LdltPivotsInPlace(Matrix& W, Vec<M>& inv_d) {
  double min_pivot = std::numeric_limits<double>::infinity();
  for (int j = 0; j < M; ++j) {
    const double d = W(j, j);
    if (!(d > 0)) return 0;
    min_pivot = std::min(min_pivot, d);
    const double inv = 1 / d;
    inv_d(j) = inv;
    Vec<M> u;
    for (int i = j + 1; i < M; ++i) u(i) = W(i, j) * inv;
    for (int c = j + 1; c < M; ++c) {
      for (int i = c; i < M; ++i) W(i, c) -= W(i, j) * u(c);
    }
    for (int i = j + 1; i < M; ++i) W(i, j) = u(i);
  }
  return min_pivot;
}

// C⁻¹ from C = U D Uᵀ: X = U⁻¹ (unit lower, no divisions), C⁻¹ = Xᵀ D⁻¹ X, scaled on both
// sides by diag(s): returns diag(s) C⁻¹ diag(s).
template <int M, typename Matrix>
Mat<M> ScaledInverseFromLdlt(const Matrix& U, const Vec<M>& inv_d, const Vec<M>& s) {
  Mat<M> X;
  for (int j = 0; j < M; ++j) {
    X(j, j) = 1;
    for (int i = j + 1; i < M; ++i) {
      double x = -U(i, j);
      for (int k = j + 1; k < i; ++k) x -= U(i, k) * X(k, j);
      X(i, j) = x;
    }
  }
  // C⁻¹(i, j) = Σ_{k ≥ max(i, j)} X(k, i) X(k, j) / d_k, one triangle then mirrored, with
  // the rows of X divided by d_k once. (A triangularView product here would run Eigen's
  // blocked GEMM kernel, slower at M ≤ 6.)
  Mat<M> XD;
  for (int j = 0; j < M; ++j) {
    for (int k = j; k < M; ++k) XD(k, j) = X(k, j) * inv_d(k);
  }
  Mat<M> result;
  for (int j = 0; j < M; ++j) {
    for (int i = j; i < M; ++i) {
      double sum = 0;
      for (int k = i; k < M; ++k) sum += X(k, i) * XD(k, j);
      result(i, j) = result(j, i) = sum * s(i) * s(j);
    }
  }
  return result;
}

// The factorisation of A shared by the task model: A = U D Uᵀ, U unit lower (row-major, the
// rows the substitutions read), with the pivots' reciprocals and square roots (for the
// Cholesky factor L = U D^½ the model publishes, off the critical path of the pivots).
struct MassFactor {
  double U[kMaxDof][kMaxDof];
  double inv_d[kMaxDof];
  double sqrt_d[kMaxDof];
  double inv_sqrt_d[kMaxDof];
};

// A (n × n, lower part read) → f, and L = U D^½ into `L` when keep_l. False when A is not
// positive definite (a pivot at or below kMassPivotTol of A's largest diagonal, or not a
// number). Right-looking, as LdltPivots. N > 0 is n known at compile time (every loop bound
// a constant the compiler unrolls); N = 0 reads n from A.
template <int N>
bool FactorMassMatrix(const MatrixX& A, MassFactor& f, bool keep_l, MatrixX& L) {
  const int n = N > 0 ? N : static_cast<int>(A.rows());
  if (keep_l) L.resize(n, n);
  double scale = 0;
  for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(A(i, i)));
  if (!(scale > 0) || !std::isfinite(scale)) {
    if (keep_l) L.setZero();
    return false;
  }
  const double min_pivot = kMassPivotTol * scale;
  double W[kMaxDof][kMaxDof];  // W[c][i]: entry (i, c), i ≥ c, of the trailing block
  for (int c = 0; c < n; ++c) {
    for (int i = c; i < n; ++i) W[c][i] = A(i, c);
  }
  for (int j = 0; j < n; ++j) {
    const double d = W[j][j];
    if (!(d > min_pivot)) {
      if (keep_l) L.setZero();
      return false;
    }
    const double inv = 1 / d;  // the only use of the divide unit on the pivots' chain
    f.inv_d[j] = inv;
    f.sqrt_d[j] = d;  // its root below
    const double* wj = W[j];
    for (int i = j + 1; i < n; ++i) f.U[i][j] = wj[i] * inv;
    for (int c = j + 1; c < n; ++c) {
      const double u = f.U[c][j];
      double* wc = W[c];
      for (int i = c; i < n; ++i) wc[i] -= wj[i] * u;
    }
  }
  if (!keep_l) return true;  // the square roots are for L and Y only
  // The square roots after the chain: independent of each other, they overlap (and do not
  // hold the divide unit, which they share, while the next pivot waits for its division).
  for (int i = 0; i < n; ++i) {
    f.sqrt_d[i] = std::sqrt(f.sqrt_d[i]);
    f.inv_sqrt_d[i] = f.sqrt_d[i] * f.inv_d[i];
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) L(i, j) = 0;
    L(j, j) = f.sqrt_d[j];
    for (int i = j + 1; i < n; ++i) L(i, j) = f.U[i][j] * f.sqrt_d[j];
  }
  return true;
}

// One row z of Z = U⁻¹ [J0ᵀ extra…] (M + E entries), with u = its first M entries over the
// pivot d_i, into the M × (M + E) Gram matrix G = Zᵀ D⁻¹ Z = YᵀY (J0 A⁻¹ J0ᵀ, then
// J0 A⁻¹ b, …). Whole columns: a column-major rank-1 update runs in packets, so the full block
// costs less than its lower triangle alone would (which is all the scaling and the
// factorisation below read). The first row assigns rather than adds: Eigen fills a Zero() one
// scalar at a time, which costs as much as a rank-1 update here.
template <int M, int E>
EIGEN_STRONG_INLINE void AddGramRow(const Eigen::Matrix<double, 1, M>& u,
                                    const Eigen::Matrix<double, 1, M + E>& z, bool first,
                                    Eigen::Matrix<double, M, M + E>& G) {
  if (first) {
    G.noalias() = u.transpose() * z;
  } else {
    G.noalias() += u.transpose() * z;
  }
}

// The task model from A's factor: M task rows, N as in FactorMassMatrix. kFormLambda: Λ0, μ0
// and p0 as matrices and vectors (the general model); otherwise only what LambdaTimes needs
// (OperationalSpaceModel::form_lambda), with b and g entering as their sum.
template <int M, int N, bool kFormLambda>
void CalcTaskModel(const MassFactor& f, const VectorX& b, const VectorX& g,
                   const Eigen::Ref<const Eigen::VectorXd>& v,
                   const OperationalSpaceOptions& options, OperationalSpaceModel& os) {
  const int n = N > 0 ? N : os.nv;
  // J0 has exactly M rows: a fixed-row view reads its columns without runtime strides.
  const Eigen::Map<const Eigen::Matrix<double, M, Eigen::Dynamic>> J(os.J.data(), M, n);
  // Z = U⁻¹ [J0ᵀ  b  g] (or [J0ᵀ  b + g]) by forward substitution, row by row (rows are
  // short: M + E, fixed size). With Y = D^-½ Z = L⁻¹ [J0ᵀ b g], the Gram matrix
  // YᵀY = Zᵀ D⁻¹ Z holds J0 A⁻¹ J0ᵀ, J0 A⁻¹ b and J0 A⁻¹ g (one rank-1 update per row,
  // AddGramRow); Y itself, which needs the pivots' square roots, only when it is kept.
  constexpr int E = kFormLambda ? 2 : 1;
  using Row = Eigen::Matrix<double, 1, M + E>;
  Eigen::Matrix<double, kMaxDof, M + E, Eigen::RowMajor> Z;
  Eigen::Matrix<double, M, M + E> G;
  if (n == 0) G.setZero();
  const bool keep_y = os.keep_factors;
  if (keep_y) os.Y.resize(n, M);
  for (int i = 0; i < n; ++i) {
    Row row;
    row.template head<M>() = J.col(i).transpose();
    if constexpr (kFormLambda) {
      row(M) = b(i);
      row(M + 1) = g(i);
    } else {
      row(M) = b(i) + g(i);
    }
    const double* Ui = f.U[i];
    for (int k = 0; k < i; ++k) row -= Ui[k] * Z.row(k);
    Z.row(i) = row;
    if (keep_y) os.Y.row(i) = row.template head<M>() * f.inv_sqrt_d[i];
    const Eigen::Matrix<double, 1, M> u = row.template head<M>() * f.inv_d[i];
    AddGramRow<M, E>(u, row, i == 0, G);
  }
  // Jacobi scaling: C = D Λ⁻¹ D with a unit diagonal.
  double max_diag = 0;
  for (int i = 0; i < M; ++i) max_diag = std::max(max_diag, G(i, i));
  // C's factor: in the model's storage when it is kept there (form_lambda = false).
  Mat<M> local_factor;
  if constexpr (!kFormLambda) os.lambda_factor.resize(M, M);
  Eigen::Map<Mat<M>> U(kFormLambda ? local_factor.data() : os.lambda_factor.data());
  Vec<M> inv_pivot, d;
  if (!(max_diag > 0)) {  // the point does not move (a link fixed to the base)
    os.status = OperationalSpaceStatus::kNearSingular;
    os.min_pivot = 0;
    // Λ0 = 0: D = 0 with the identity for C's factor.
    U.setIdentity();
    inv_pivot.setOnes();
    d.setZero();
  } else {
    for (int i = 0; i < M; ++i) d(i) = 1 / std::sqrt(std::max(G(i, i), kZeroRowTol * max_diag));
    // The lower triangle of C + shift I (only that is factored).
    auto scaled = [&](double shift) {
      for (int j = 0; j < M; ++j) {
        for (int i = j; i < M; ++i) U(i, j) = d(i) * G(i, j) * d(j);
        U(j, j) += shift;
      }
    };
    scaled(0);
    const double pivot = LdltPivotsInPlace<M>(U, inv_pivot);
    os.min_pivot = pivot;
    if (pivot >= options.pivot_threshold) {
      os.status = OperationalSpaceStatus::kOk;
    } else {
      os.status = OperationalSpaceStatus::kNearSingular;
      const double w = 1 - pivot / options.pivot_threshold;
      scaled(options.max_damping * w * w);
      // C is positive semi-definite and δ² > 0 (w > 0 here), so this factorisation succeeds.
      const double damped_pivot = LdltPivotsInPlace<M>(U, inv_pivot);
      FM_DEMAND(damped_pivot > 0, "damped task-space matrix must be positive definite");
    }
  }
  const Vec<M> jdot_v = os.jdot_v;
  if constexpr (kFormLambda) {
    const Mat<M> lambda =
        max_diag > 0 ? ScaledInverseFromLdlt<M>(U, inv_pivot, d) : Mat<M>(Mat<M>::Zero());
    const Vec<M> ja_b = G.col(M);      // J0 A⁻¹ b
    const Vec<M> ja_g = G.col(M + 1);  // J0 A⁻¹ g
    os.lambda = lambda;
    os.mu = lambda * (ja_b - jdot_v);
    os.p = lambda * ja_g;
  } else {
    U.diagonal() = inv_pivot;  // the stored form: 1 / P on the diagonal
    os.lambda_scale = d;
    const Vec<M> ja_bg = G.col(M);  // J0 A⁻¹ (b + g)
    os.bias_acceleration = ja_bg - jdot_v;
  }
  Vec<M> twist = Vec<M>::Zero();
  for (int j = 0; j < n; ++j) twist += J.col(j) * v(j);
  os.twist = twist;
}

// FactorMassMatrix then CalcTaskModel; false when A is not positive definite.
template <int M, int N>
bool CalcModel(const MatrixX& A, const VectorX& b, const VectorX& g,
               const Eigen::Ref<const Eigen::VectorXd>& v, const OperationalSpaceOptions& options,
               OperationalSpaceModel& os) {
  MassFactor factor;
  if (!FactorMassMatrix<N>(A, factor, os.keep_factors, os.L)) return false;
  if (os.form_lambda) {
    CalcTaskModel<M, N, true>(factor, b, g, v, options, os);
  } else {
    CalcTaskModel<M, N, false>(factor, b, g, v, options, os);
  }
  return true;
}

void ZeroOutputs(OperationalSpaceModel& os) {
  if (os.form_lambda) {
    os.lambda.setZero(os.dim, os.dim);
    os.mu.setZero(os.dim);
    os.p.setZero(os.dim);
  } else {
    os.lambda_factor.setIdentity(os.dim, os.dim);
    os.lambda_scale.setZero(os.dim);
    os.bias_acceleration.setZero(os.dim);
  }
  if (os.keep_factors) os.Y.setZero(os.nv, os.dim);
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
  os.lambda_factor.setIdentity(os.dim, os.dim);
  os.lambda_scale.setZero(os.dim);
  os.bias_acceleration.setZero(os.dim);
  return os;
}

namespace {

// The model overload of CalcOperationalSpaceModel, with or without the check of v.
void ModelAtPoint(const RobotModel& model, const RobotData& data, int frame,
                  const Eigen::Vector3d& p_LP, const Eigen::Ref<const Eigen::VectorXd>& v,
                  const OperationalSpaceOptions& options, bool check_v, OperationalSpaceModel& os) {
  FM_DEMAND(os.nv == model.nv && os.dim == model.TaskDimension(),
            "OperationalSpaceModel was made for another model");
  FM_DEMAND(data.nv == model.nv, "RobotData was made for another model");
  Jacobian J6;
  Vector6 jdot_v6;
  Eigen::Vector3d p_WP;
  if (check_v) {
    CalcPointKinematics(model, data, frame, p_LP, v, J6, jdot_v6, p_WP);  // checks its arguments
  } else {
    detail::PointKinematicsUnchecked(model, data, frame, p_LP, v, J6, jdot_v6, p_WP);
  }
  CalcOperationalSpaceModel(J6, jdot_v6, p_WP, data.mass_matrix, data.bias, data.gravity, v,
                            options, os);
}

}  // namespace

void CalcOperationalSpaceModel(const RobotModel& model, const RobotData& data, int frame,
                               const Eigen::Vector3d& p_LP,
                               const Eigen::Ref<const Eigen::VectorXd>& v,
                               const OperationalSpaceOptions& options, OperationalSpaceModel& os) {
  ModelAtPoint(model, data, frame, p_LP, v, options, /*check_v=*/true, os);
}

void detail::OperationalSpaceModelUnchecked(const RobotModel& model, const RobotData& data,
                                            int frame, const Eigen::Vector3d& p_LP,
                                            const Eigen::Ref<const Eigen::VectorXd>& v,
                                            const OperationalSpaceOptions& options,
                                            OperationalSpaceModel& os) {
  ModelAtPoint(model, data, frame, p_LP, v, options, /*check_v=*/false, os);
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
  // The built-in shapes with their sizes fixed at compile time (spatial free body and 6-axis
  // arms, arm7, planar3r and the planar free body), any other through the runtime-n path.
  bool ok;
  if (os.dim == 6) {
    ok = os.nv == 6   ? CalcModel<6, 6>(A, b, g, v, options, os)
         : os.nv == 7 ? CalcModel<6, 7>(A, b, g, v, options, os)
                      : CalcModel<6, 0>(A, b, g, v, options, os);
  } else {
    ok = os.nv == 3 ? CalcModel<3, 3>(A, b, g, v, options, os)
                    : CalcModel<3, 0>(A, b, g, v, options, os);
  }
  if (!ok) {
    os.status = OperationalSpaceStatus::kMassMatrixSingular;
    ZeroOutputs(os);
    os.twist.noalias() = os.J.lazyProduct(v);
  }
}

void MoveReferencePoint(const OperationalSpaceModel& at_w, const Eigen::Vector3d& p_WO,
                        OperationalSpaceModel& out) {
  FM_DEMAND(p_WO.allFinite(), "MoveReferencePoint: non-finite point");
  FM_DEMAND(at_w.form_lambda, "MoveReferencePoint: the model was computed without Λ0");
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
    for (int i = 0; i < n && at_w.keep_factors; ++i) {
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
  }
  for (int j = 0; j < n && at_w.keep_factors; ++j) {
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
  FM_DEMAND(os.keep_factors, "ProjectToNullSpace: the model was computed without its factors");
  FM_DEMAND(os.form_lambda, "ProjectToNullSpace: the model was computed without Λ0");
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
