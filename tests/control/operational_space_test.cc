// The operational-space model (eqs. 8–10, 17–18) against direct dense formulas written here
// with Eigen's general inverses (an independent route: no Cholesky, no Gram trick), the
// decoupling-point change against a direct recomputation at the new point, the null-space
// projector against its defining property, and the singular cases (bounded, flagged, never
// NaN).

#include "control/operational_space.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>
#include <vector>

#include "control/robot_dynamics.h"
#include "control/robot_loader.h"
#include "tests/control/model_zoo.h"
#include "tests/support/sample_scale.h"

namespace finemotion::control {
namespace {

using test_support::Samples;

// Identities between two exact computations: rounding only, amplified by the conditioning
// of A and Λ (below 1e4 at the states kept), relative to the largest entry.
constexpr double kIdentityTol = 1e-9;
// States are kept for the dense comparisons only when the task is well conditioned: the
// smallest pivot of the scaled Cholesky above this (far above the regularisation threshold
// 1e-6, so every compared Λ is the exact inverse, and the dense inverses lose at most ~1e-12).
constexpr double kWellConditionedPivot = 1e-4;
// Two evaluations from one factor (the formed Λ0 and its solves) that differ only in the
// order of their roundings.
constexpr double kFactoredTol = 1e-12;

double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

struct State {
  Eigen::VectorXd q, v;
};

State RandomState(const RobotModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-1.5, 1.5);
  State s{Eigen::VectorXd(model.nq), Eigen::VectorXd(model.nv)};
  for (int i = 0; i < model.nq; ++i) s.q(i) = angle(rng);
  if (model.kind == RobotKind::kFreeBody) s.q.tail<4>().normalize();
  for (int i = 0; i < model.nv; ++i) s.v(i) = rate(rng);
  return s;
}

Eigen::Vector3d RandomPoint(std::mt19937& rng, bool planar) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  return Eigen::Vector3d(u(rng), u(rng), planar ? 0.0 : u(rng));
}

// Dense reference: J, J̇q̇ at the point, then Λ, μ, p from the textbook formulas.
struct Dense {
  Eigen::MatrixXd J, lambda, jbar;
  Eigen::VectorXd jdot_v, mu, p;
};

Dense DenseModel(const RobotModel& model, RobotData& data, int frame, const Eigen::Vector3d& p_LP,
                 const Eigen::VectorXd& v) {
  Jacobian J6;
  CalcJacobian(model, data, frame, p_LP, J6);
  const Vector6 jdv6 = CalcJacobianDotTimesV(model, data, frame, p_LP, v);
  const int m = model.TaskDimension();
  Dense d;
  d.J.resize(m, model.nv);
  d.jdot_v.resize(m);
  if (m == 6) {
    d.J = J6;
    d.jdot_v = jdv6;
  } else {
    d.J << J6.row(0), J6.row(1), J6.row(5);
    d.jdot_v << jdv6(0), jdv6(1), jdv6(5);
  }
  const Eigen::MatrixXd A = data.mass_matrix;
  const Eigen::MatrixXd A_inv = A.inverse();
  d.lambda = (d.J * A_inv * d.J.transpose()).inverse();
  d.jbar = A_inv * d.J.transpose() * d.lambda;
  d.mu = d.jbar.transpose() * data.bias - d.lambda * d.jdot_v;
  d.p = d.jbar.transpose() * data.gravity;
  return d;
}

TEST(OperationalSpace, SquareJacobianGivesJInverseTransposeAJInverse) {
  // PUMA 560: J0 is 6 × 6, so Λ0 = J⁻ᵀ A J⁻¹, μ0 = J⁻ᵀ b − Λ0 J̇ q̇, p0 = J⁻ᵀ g (eqs. 8–10).
  const RobotModel model = LoadRobot("puma560");
  RobotData data = MakeData(model);
  OperationalSpaceModel os = MakeOperationalSpaceModel(model);
  std::mt19937 rng(560);
  int compared = 0;
  for (int k = 0; k < Samples(400); ++k) {
    const State s = RandomState(model, rng);
    CalcJointSpaceModel(model, s.q, s.v, data);
    const Eigen::Vector3d p_LP(0.02, -0.01, 0.05);
    CalcOperationalSpaceModel(model, data, model.tip_frame, p_LP, s.v, {}, os);
    if (os.min_pivot < kWellConditionedPivot) continue;  // near a singularity
    ++compared;
    Jacobian J6;
    CalcJacobian(model, data, model.tip_frame, p_LP, J6);
    const Eigen::MatrixXd J = J6;
    const Eigen::MatrixXd J_inv = J.inverse();
    const Eigen::MatrixXd A = data.mass_matrix;
    const Eigen::MatrixXd lambda = J_inv.transpose() * A * J_inv;
    const Eigen::VectorXd jdv = CalcJacobianDotTimesV(model, data, model.tip_frame, p_LP, s.v);
    const Eigen::VectorXd mu = J_inv.transpose() * Eigen::VectorXd(data.bias) - lambda * jdv;
    const Eigen::VectorXd p = J_inv.transpose() * Eigen::VectorXd(data.gravity);
    EXPECT_EQ(os.status, OperationalSpaceStatus::kOk);
    EXPECT_LT(RelativeError(os.lambda, lambda), kIdentityTol) << k;
    EXPECT_LT(RelativeError(os.mu, mu), kIdentityTol) << k;
    EXPECT_LT(RelativeError(os.p, p), kIdentityTol) << k;
    EXPECT_LT(RelativeError(os.twist, J * s.v), kIdentityTol) << k;
  }
  EXPECT_GT(compared, Samples(400) / 2);  // most random states are well conditioned
}

TEST(OperationalSpace, MatchesDenseFormulasOnEveryModel) {
  // The dynamically consistent inverse J̄ = A⁻¹ Jᵀ Λ for the redundant arm, the planar rows
  // for the planar models, the free body's closed form.
  std::mt19937 rng(18);
  for (const auto& [name, model] : test_support::AllModels()) {
    if (model.nv < model.TaskDimension()) continue;  // always singular: tested below
    RobotData data = MakeData(model);
    OperationalSpaceModel os = MakeOperationalSpaceModel(model);
    int compared = 0;
    for (int k = 0; k < Samples(100); ++k) {
      const State s = RandomState(model, rng);
      const Eigen::Vector3d p_LP = RandomPoint(rng, model.planar);
      CalcJointSpaceModel(model, s.q, s.v, data);
      CalcOperationalSpaceModel(model, data, model.tip_frame, p_LP, s.v, {}, os);
      if (os.min_pivot < kWellConditionedPivot) continue;
      ++compared;
      const Dense d = DenseModel(model, data, model.tip_frame, p_LP, s.v);
      EXPECT_LT(RelativeError(os.J, d.J), kIdentityTol) << name;
      EXPECT_LT(RelativeError(os.jdot_v, d.jdot_v), kIdentityTol) << name;
      EXPECT_LT(RelativeError(os.lambda, d.lambda), kIdentityTol) << name;
      EXPECT_LT(RelativeError(os.mu, d.mu), kIdentityTol) << name;
      EXPECT_LT(RelativeError(os.p, d.p), kIdentityTol) << name;
    }
    EXPECT_GT(compared, 0) << name;
  }
}

TEST(OperationalSpace, MovingTheDecouplingPointEqualsDirectRecomputation) {
  // Eqs. 17–18: the model computed at W and moved to O equals the model computed at O.
  std::mt19937 rng(1718);
  for (const auto& [name, model] : test_support::AllModels()) {
    if (model.nv < model.TaskDimension()) continue;
    RobotData data = MakeData(model);
    OperationalSpaceModel at_w = MakeOperationalSpaceModel(model);
    OperationalSpaceModel direct = at_w, moved = at_w;
    int compared = 0;
    for (int k = 0; k < Samples(100); ++k) {
      const State s = RandomState(model, rng);
      const Eigen::Vector3d p_LW = RandomPoint(rng, model.planar);
      const Eigen::Vector3d p_LO = RandomPoint(rng, model.planar);
      CalcJointSpaceModel(model, s.q, s.v, data);
      CalcOperationalSpaceModel(model, data, model.tip_frame, p_LW, s.v, {}, at_w);
      CalcOperationalSpaceModel(model, data, model.tip_frame, p_LO, s.v, {}, direct);
      if (at_w.min_pivot < kWellConditionedPivot || direct.min_pivot < kWellConditionedPivot) {
        continue;
      }
      ++compared;
      MoveReferencePoint(at_w, direct.p_WP, moved);
      EXPECT_LT(RelativeError(moved.J, direct.J), kIdentityTol) << name;
      EXPECT_LT(RelativeError(moved.twist, direct.twist), kIdentityTol) << name;
      EXPECT_LT(RelativeError(moved.jdot_v, direct.jdot_v), kIdentityTol) << name;
      EXPECT_LT(RelativeError(moved.lambda, direct.lambda), kIdentityTol) << name;
      EXPECT_LT(RelativeError(moved.mu, direct.mu), kIdentityTol) << name;
      EXPECT_LT(RelativeError(moved.p, direct.p), kIdentityTol) << name;
      EXPECT_LT(RelativeError(moved.Y, direct.Y), kIdentityTol) << name;
      // In place (out aliases the input) gives the same.
      MoveReferencePoint(at_w, direct.p_WP, at_w);
      EXPECT_LT(RelativeError(at_w.lambda, direct.lambda), kIdentityTol) << name;
      EXPECT_LT(RelativeError(at_w.mu, direct.mu), kIdentityTol) << name;
    }
    EXPECT_GT(compared, 0) << name;
  }
}

// Two settings of the model (`full`, `lean`) at one state and a random point of the tip link:
// the outputs neither setting touches must come out bit-identical.
void CalcBothAtRandomPoint(const RobotModel& model, const State& s, std::mt19937& rng,
                           RobotData& data, OperationalSpaceModel& full,
                           OperationalSpaceModel& lean, const std::string& name) {
  const Eigen::Vector3d p_LO = RandomPoint(rng, model.planar);
  CalcJointSpaceModel(model, s.q, s.v, data);
  CalcOperationalSpaceModel(model, data, model.tip_frame, p_LO, s.v, {}, full);
  CalcOperationalSpaceModel(model, data, model.tip_frame, p_LO, s.v, {}, lean);
  EXPECT_EQ(full.status, lean.status) << name;
  EXPECT_EQ(full.min_pivot, lean.min_pivot) << name;
  EXPECT_EQ(full.J, lean.J) << name;
  EXPECT_EQ(full.twist, lean.twist) << name;
  EXPECT_EQ(full.jdot_v, lean.jdot_v) << name;
}

TEST(OperationalSpace, WithoutFactorsTheModelIsTheSame) {
  // keep_factors = false (the controller's setting) skips L and Y only: every other output is
  // bit-identical, and ProjectToNullSpace, which needs them, refuses the model.
  std::mt19937 rng(2024);
  for (const auto& [name, model] : test_support::AllModels()) {
    RobotData data = MakeData(model);
    OperationalSpaceModel full = MakeOperationalSpaceModel(model), lean = full;
    lean.keep_factors = false;
    for (int k = 0; k < Samples(20); ++k) {
      const State s = RandomState(model, rng);
      CalcBothAtRandomPoint(model, s, rng, data, full, lean, name);
      EXPECT_EQ(full.lambda, lean.lambda) << name;
      EXPECT_EQ(full.mu, lean.mu) << name;
      EXPECT_EQ(full.p, lean.p) << name;
    }
    const VectorX tau0 = VectorX::Ones(model.nv);
    VectorX out(model.nv);
    EXPECT_ANY_THROW(ProjectToNullSpace(lean, tau0, out)) << name;
  }
}

// Λ0 X through the factor (form_lambda = false) against the formed Λ0 times X, and Λ0 times
// the kept J0 A⁻¹ (b + g) − J̇0 q̇ against μ0 + p0: the same damped factor behind both, so
// they agree to rounding, relative to the largest entry.
template <int M>
void ExpectFactorGivesTheFormedModel(const OperationalSpaceModel& full,
                                     const OperationalSpaceModel& lean, std::mt19937& rng,
                                     const std::string& where) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, M, 3> X;
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < 3; ++j) X(i, j) = u(rng);
  }
  const Eigen::Matrix<double, M, M> lambda = full.lambda;
  const Eigen::Matrix<double, M, 3> expected = lambda * X;
  EXPECT_LT(RelativeError(LambdaTimes(lean, X), expected), kFactoredTol) << where;
  const Eigen::Matrix<double, M, 1> bias = lean.bias_acceleration;
  const Eigen::Matrix<double, M, 1> mu_p = full.mu + full.p;
  EXPECT_LT(RelativeError(LambdaTimes(lean, bias), mu_p), kFactoredTol) << where;
}

TEST(OperationalSpace, FactoredLambdaEqualsTheFormedModel) {
  // form_lambda = false (the controller's setting) keeps the factor instead of Λ0, μ0, p0:
  // every other output is bit-identical and LambdaTimes gives what the formed model gives,
  // at random states and on sweeps into the singularities (where the damped factor acts).
  std::mt19937 rng(77);
  struct Sweep {
    const char* robot;
    int joint;  // driven toward 0, where the arm is singular
  };
  const Sweep sweeps[] = {{"puma560", 4}, {"planar3r", 1}, {"arm7", 3}};
  int near_singular = 0;
  for (const auto& [name, model] : test_support::AllModels()) {
    RobotData data = MakeData(model);
    OperationalSpaceModel full = MakeOperationalSpaceModel(model), lean = full;
    full.keep_factors = lean.keep_factors = false;
    lean.form_lambda = false;
    std::vector<State> states;
    for (int k = 0; k < Samples(50); ++k) states.push_back(RandomState(model, rng));
    for (const Sweep& sweep : sweeps) {
      if (name != sweep.robot) continue;
      State s = RandomState(model, rng);
      for (double x = 0.2; x > 1e-9; x *= 0.8) {
        s.q(sweep.joint) = x;
        states.push_back(s);
      }
    }
    for (const State& s : states) {
      CalcBothAtRandomPoint(model, s, rng, data, full, lean, name);
      if (full.status == OperationalSpaceStatus::kNearSingular) ++near_singular;
      if (full.dim == 6) {
        ExpectFactorGivesTheFormedModel<6>(full, lean, rng, name);
      } else {
        ExpectFactorGivesTheFormedModel<3>(full, lean, rng, name);
      }
    }
  }
  EXPECT_GT(near_singular, 10);  // the sweeps reach the damped factor
}

TEST(OperationalSpace, NullSpaceTorqueProducesNoTaskAcceleration) {
  // Dynamic consistency (Khatib 1987): J A⁻¹ (I − Jᵀ J̄ᵀ) Γ0 = 0 for any Γ0, so the posture
  // torque of the 7-DOF arm does not accelerate the task; and it is not zero (a projector
  // onto a 1-D null space, not the zero map).
  const RobotModel model = LoadRobot("arm7");
  RobotData data = MakeData(model);
  OperationalSpaceModel os = MakeOperationalSpaceModel(model);
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  for (int k = 0; k < Samples(200); ++k) {
    const State s = RandomState(model, rng);
    CalcJointSpaceModel(model, s.q, s.v, data);
    CalcOperationalSpaceModel(model, data, model.tip_frame, Eigen::Vector3d(0, 0, 0.1), s.v, {},
                              os);
    if (os.min_pivot < kWellConditionedPivot) continue;
    Eigen::VectorXd tau0(7), tau_null(7);
    for (int i = 0; i < 7; ++i) tau0(i) = 10 * n01(rng);
    ProjectToNullSpace(os, tau0, tau_null);
    const Eigen::MatrixXd A_inv = Eigen::MatrixXd(data.mass_matrix).inverse();
    const Eigen::MatrixXd J = os.J;
    const Eigen::VectorXd task_acc = J * A_inv * tau_null;
    const double scale = (J * A_inv * tau0).cwiseAbs().maxCoeff();
    EXPECT_LT(task_acc.cwiseAbs().maxCoeff(), kIdentityTol * std::max(1.0, scale)) << k;
    EXPECT_GT(tau_null.norm(), 1e-6 * tau0.norm()) << k;
    // A projector: applying it twice changes nothing.
    Eigen::VectorXd twice(7);
    ProjectToNullSpace(os, tau_null, twice);
    EXPECT_LT(RelativeError(twice, tau_null), kIdentityTol) << k;
  }
}

TEST(OperationalSpace, SingularitiesAreFlaggedBoundedAndNeverNaN) {
  // PUMA wrist singularity (q5 = 0: axes 4 and 6 align), planar 3R stretched (q2 = 0), and
  // the two-link planar arm, which can never span (x, y, θ).
  struct Case {
    const char* robot;
    Eigen::VectorXd q;
  };
  Eigen::VectorXd puma(6), planar3r(3), two_link(2);
  puma << 0.3, -0.5, 0.8, 0.4, 0.0, -0.2;
  planar3r << 0.4, 0.0, 0.7;
  two_link << 0.3, 0.9;
  std::vector<Case> cases = {{"puma560", puma}, {"planar3r", planar3r}};
  for (auto& c : cases) {
    const RobotModel model = LoadRobot(c.robot);
    RobotData data = MakeData(model);
    OperationalSpaceModel os = MakeOperationalSpaceModel(model);
    const Eigen::VectorXd v = Eigen::VectorXd::Constant(model.nv, 0.5);
    CalcJointSpaceModel(model, c.q, v, data);
    CalcOperationalSpaceModel(model, data, model.tip_frame, Eigen::Vector3d::Zero(), v, {}, os);
    EXPECT_EQ(os.status, OperationalSpaceStatus::kNearSingular) << c.robot;
    EXPECT_LT(os.min_pivot, 1e-10) << c.robot;  // exactly singular up to rounding
    EXPECT_TRUE(os.lambda.allFinite() && os.mu.allFinite() && os.p.allFinite()) << c.robot;
    // Bounded: the scaled Λ is at most 1 / max_damping.
    const Eigen::VectorXd d = (Eigen::MatrixXd(os.J) * Eigen::MatrixXd(data.mass_matrix).inverse() *
                               Eigen::MatrixXd(os.J).transpose())
                                  .diagonal();
    const Eigen::MatrixXd scaled =
        d.cwiseSqrt().asDiagonal() * Eigen::MatrixXd(os.lambda) * d.cwiseSqrt().asDiagonal();
    EXPECT_LE(scaled.norm(), 1.0001 / OperationalSpaceOptions{}.max_damping) << c.robot;

    // Approaching the singularity, Λ stays continuous across the threshold: no jump between
    // the last exact and the first regularised state.
    Eigen::VectorXd q = c.q;
    const int joint = std::string(c.robot) == "puma560" ? 4 : 1;
    const double kThreshold = OperationalSpaceOptions{}.pivot_threshold;
    double previous_pivot = 1;
    Eigen::MatrixXd previous;
    bool crossed = false;
    for (double x = 0.2; x > 1e-7; x *= 0.97) {
      q(joint) = x;
      CalcJointSpaceModel(model, q, v, data);
      CalcOperationalSpaceModel(model, data, model.tip_frame, Eigen::Vector3d::Zero(), v, {}, os);
      ASSERT_TRUE(os.lambda.allFinite()) << c.robot;
      const Eigen::MatrixXd lambda = os.lambda;
      if (previous_pivot >= kThreshold && os.min_pivot < kThreshold) {
        crossed = true;
        // The step in q is 3 %, so Λ moves by a few per cent of its size at most.
        EXPECT_LT(RelativeError(lambda, previous), 0.5) << c.robot << " at " << x;
      }
      previous_pivot = os.min_pivot;
      previous = lambda;
    }
    EXPECT_TRUE(crossed) << c.robot;
  }
  const RobotModel model = LoadUrdfFile(FINEMOTION_SOURCE_DIR "/data/robots/two_link_planar.urdf");
  RobotData data = MakeData(model);
  OperationalSpaceModel os = MakeOperationalSpaceModel(model);
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(2, 0.5);
  CalcJointSpaceModel(model, two_link, v, data);
  CalcOperationalSpaceModel(model, data, model.tip_frame, Eigen::Vector3d::Zero(), v, {}, os);
  EXPECT_EQ(os.status, OperationalSpaceStatus::kNearSingular);
  EXPECT_TRUE(os.lambda.allFinite() && os.mu.allFinite() && os.p.allFinite());
}

TEST(OperationalSpace, MassMatrixNotPositiveDefiniteIsReported) {
  // A massless last link: A is singular; the model says so instead of dividing by zero.
  RobotModel model = MakeEmptyTree("massless_tip", "base");
  MassProperties heavy;
  heavy.mass = 2;
  heavy.com = Eigen::Vector3d(0.2, 0, 0);
  heavy.inertia_com = Eigen::Vector3d(0.01, 0.02, 0.02).asDiagonal();
  const int l1 = AddJoint(model, "j1", JointType::kRevolute, 0, Eigen::Isometry3d::Identity(), "l1",
                          Eigen::Isometry3d::Identity(), heavy);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.4, 0, 0);
  AddJoint(model, "j2", JointType::kRevolute, l1, X, "l2", Eigen::Isometry3d::Identity(),
           MassProperties{});
  FinishModel(model);
  RobotData data = MakeData(model);
  OperationalSpaceModel os = MakeOperationalSpaceModel(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(2, 0.3), v = Eigen::VectorXd::Zero(2);
  CalcJointSpaceModel(model, q, v, data);
  CalcOperationalSpaceModel(model, data, model.tip_frame, Eigen::Vector3d::Zero(), v, {}, os);
  EXPECT_EQ(os.status, OperationalSpaceStatus::kMassMatrixSingular);
  EXPECT_TRUE(os.lambda.allFinite() && os.mu.allFinite() && os.p.allFinite());
}

TEST(OperationalSpace, InvalidInputThrows) {
  const RobotModel model = LoadRobot("planar3r");
  RobotData data = MakeData(model);
  OperationalSpaceModel os = MakeOperationalSpaceModel(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(3, 0.3), v = Eigen::VectorXd::Zero(3);
  CalcJointSpaceModel(model, q, v, data);
  EXPECT_THROW(CalcOperationalSpaceModel(model, data, 99, Eigen::Vector3d::Zero(), v, {}, os),
               std::invalid_argument);
  EXPECT_THROW(CalcOperationalSpaceModel(model, data, model.tip_frame, Eigen::Vector3d(NAN, 0, 0),
                                         v, {}, os),
               std::invalid_argument);
  EXPECT_THROW(CalcOperationalSpaceModel(model, data, model.tip_frame, Eigen::Vector3d::Zero(),
                                         Eigen::VectorXd::Zero(2), {}, os),
               std::invalid_argument);
  OperationalSpaceOptions bad;
  bad.pivot_threshold = 0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("pivot_threshold"), std::string::npos);
}

}  // namespace
}  // namespace finemotion::control
