// The hybrid controller in closed loop on the free object (the ideal-decoupling plant of the
// paper) with a test-local plant: v̇ = A⁻¹ (Γ + Γ_ext − b − g), semi-implicit Euler, q by
// IntegrateConfiguration, the controller and the plant both at kPeriod. Each test compares
// with something independent: the closed-form second-order response, the static force
// balance against a spring wall, the sign of the moment about O (PHYSICS.md §3, docs/
// contact.md "The sign of eq. 20"), and the fault and saturation rules.

#include "control/hybrid_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>

#include "control/robot_dynamics.h"
#include "control/robot_loader.h"

namespace finemotion::control {
namespace {

constexpr double kPeriod = 1e-4;  // s, 10 kHz: the discretisation error stays ~1e-3 of a step

struct Plant {
  RobotModel model;
  RobotData data;
  Eigen::VectorXd q, v;
  double h = kPeriod;  // s
  Plant(RobotModel m, Eigen::VectorXd q0)
      : model(std::move(m)), data(MakeData(model)), q(std::move(q0)), v(model.nv) {
    v.setZero();
  }
  // Γ_ext of a force f_W at the body point p_LR.
  Eigen::VectorXd ExternalForce(const Eigen::Vector3d& p_LR, const Eigen::Vector3d& f_W) {
    CalcForwardKinematics(model, q, data);
    Jacobian J;
    CalcJacobian(model, data, model.tip_frame, p_LR, J);
    return J.topRows<3>().transpose() * f_W;
  }
  void Step(const Eigen::VectorXd& tau, const Eigen::VectorXd& tau_ext) {
    CalcJointSpaceModel(model, q, v, data);
    const Eigen::MatrixXd A = data.mass_matrix;
    const Eigen::VectorXd vdot =
        A.llt().solve(tau + tau_ext - Eigen::VectorXd(data.bias) - Eigen::VectorXd(data.gravity));
    v += h * vdot;
    Eigen::VectorXd q_next(model.nq);
    IntegrateConfiguration(model, q, v, h, q_next);
    q = q_next;
  }
  Eigen::Isometry3d Pose() {
    CalcForwardKinematics(model, q, data);
    return CalcLinkPose(model, data, model.tip_frame);
  }
};

Eigen::VectorXd FreeBodyAt(const Eigen::Vector3d& p) {
  Eigen::VectorXd q(7);
  q << p, 1, 0, 0, 0;
  return q;
}

HybridControllerOptions Options(double omega_n, double zeta) {
  HybridControllerOptions o;
  o.control_period = kPeriod;
  o.kp_position = o.kp_orientation = omega_n * omega_n;
  o.kv_position = o.kv_orientation = 2 * zeta * omega_n;
  return o;
}

// e(t) / e0 of ë + 2ζω ė + ω² e = 0 from rest.
double SecondOrderStep(double omega, double zeta, double t) {
  if (zeta == 1) return (1 + omega * t) * std::exp(-omega * t);
  const double wd = omega * std::sqrt(1 - zeta * zeta);
  return std::exp(-zeta * omega * t) *
         (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
}

TEST(HybridController, PositionStepFollowsTheSecondOrderResponse) {
  // O off the centre of mass and off the point W where the dynamics are evaluated, gravity
  // on: with a perfect model each position axis is ë + k_v ė + k_p e = 0 (eq. 15 with
  // perfect decoupling).
  constexpr double kOmega = 20;  // rad/s
  // Semi-implicit Euler at h is first order: its response differs from the continuous one by
  // about ω h |e0| (here 2e-3 |e0|); 5 ω h leaves margin for the constant.
  constexpr double kDiscretisationTol = 5 * kOmega * kPeriod;
  for (double zeta : {1.0, 0.5}) {
    const RobotModel model = LoadRobot("free");
    Plant plant(model, FreeBodyAt(Eigen::Vector3d::Zero()));
    HybridControllerOptions options = Options(kOmega, zeta);
    HybridController controller(model, options);
    TaskSpecification task;
    task.reference_point.p_LO0 = Eigen::Vector3d(0.02, -0.01, 0.05);
    const Eigen::Vector3d target(0.1, -0.05, 0.02);
    task.position.start = Eigen::Vector3d(0.02, -0.01, 0.05) + target;
    controller.SetTask(task);
    const Eigen::Vector3d e0 = -target;  // x − x_d at t = 0
    Eigen::VectorXd tau(6);
    double worst = 0;
    for (int k = 0; k <= 3000; ++k) {  // 0.3 s: the error is down to 2 % of the step
      const double t = k * kPeriod;
      const HybridStepSummary& s = controller.Step(t, plant.q, plant.v, Vector6::Zero(), tau);
      ASSERT_EQ(s.fault, HybridFault::kNone);
      const Eigen::Vector3d expected = e0 * SecondOrderStep(kOmega, zeta, t);
      worst = std::max(worst, (s.pose_error.head<3>() - expected).norm() / e0.norm());
      EXPECT_LT(s.pose_error.tail<3>().norm(), 1e-9);  // decoupled: no rotation appears
      plant.Step(tau, Eigen::VectorXd::Zero(6));
    }
    EXPECT_LT(worst, kDiscretisationTol) << "zeta " << zeta;
    EXPECT_GT(worst, 0);  // a real comparison, not a copy of the controller's own numbers
  }
}

// A floor z = 0 against the body point C: a one-sided spring-damper.
struct Wall {
  double stiffness = 1e4;  // N/m
  double damping = 140;    // N s/m: ζ ≈ 0.7 on the 1 kg body
  Eigen::Vector3d Force(double z, double z_rate) const {
    if (z >= 0) return Eigen::Vector3d::Zero();
    return Eigen::Vector3d(0, 0, std::max(0.0, -stiffness * z - damping * z_rate));
  }
};

// Settles against the wall and returns the sensed normal force (the force the object applies
// to the wall, z component; negative when pushing down).
double PushOnWall(double estimate_mass, double force_ki) {
  MassProperties plant_mass = DefaultFreeBodyMass();
  MassProperties estimate = plant_mass;
  estimate.mass = estimate_mass;
  // 1 kHz is enough here: the wall's 100 rad/s mode gives ω h = 0.1, well inside the
  // stability of semi-implicit Euler, and the test checks a static balance.
  constexpr double kWallPeriod = 1e-3;
  Plant plant(MakeFreeBody(plant_mass), FreeBodyAt(Eigen::Vector3d(0, 0, 0.055)));
  plant.h = kWallPeriod;
  HybridControllerOptions options = Options(20, 1);
  options.control_period = kWallPeriod;
  options.force_ki = force_ki;
  // The sensor at the body origin, turned: the test gives its reading in its own axes.
  options.R_LS = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  options.p_LS = Eigen::Vector3d(0, 0, 0.02);
  HybridController controller(MakeFreeBody(estimate), options);
  const Eigen::Vector3d p_LC(0, 0, -0.05);  // bottom centre of the 0.1 m cube
  TaskSpecification task;
  task.reference_point.p_LO0 = p_LC;
  task.sigma_f = Eigen::Vector3d(1, 1, 0);
  task.position.start = Eigen::Vector3d(0, 0, 0.005);
  task.force.start = Eigen::Vector3d(0, 0, -10);  // push down with 10 N
  controller.SetTask(task);
  const Wall wall;
  Eigen::VectorXd tau(6);
  Vector6 reading = Vector6::Zero();
  double sensed_z = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Isometry3d X_WL = plant.Pose();
    const Eigen::Vector3d p_WC = X_WL * p_LC;
    Jacobian J;
    CalcJacobian(plant.model, plant.data, plant.model.tip_frame, p_LC, J);
    const double z_rate = (J * plant.v)(2);
    const Eigen::Vector3d f_R = wall.Force(p_WC.z(), z_rate);  // on the object
    // The sensor reads −f_R at C, moved to S and expressed in S.
    const Eigen::Matrix3d R_WS = X_WL.linear() * options.R_LS;
    const Eigen::Vector3d p_WS = X_WL * options.p_LS;
    reading << R_WS.transpose() * -f_R, R_WS.transpose() * (p_WC - p_WS).cross(-f_R);
    const HybridStepSummary& s = controller.Step(k * kWallPeriod, plant.q, plant.v, reading, tau);
    EXPECT_EQ(s.fault, HybridFault::kNone);
    sensed_z = s.sensed_wrench_O(2);
    plant.Step(tau, plant.ExternalForce(p_LC, f_R));
  }
  return sensed_z;
}

TEST(HybridController, ForceSetPointAgainstAStiffWallSettles) {
  // After 2 s (20 integrator time constants at k_i = 10 /s) the force error is gone.
  constexpr double kSettledTol = 1e-3;  // N, on 10 N
  EXPECT_NEAR(PushOnWall(1.0, 10), -10, kSettledTol);
  // With a 20 % heavy mass estimate the feed-forward alone over-compensates gravity by
  // Δm g, and the wall sees that much less (static balance along z); the integral removes it.
  const double delta = 0.2 * 9.81;
  EXPECT_NEAR(PushOnWall(1.2, 0), -10 + delta, kSettledTol);
  EXPECT_NEAR(PushOnWall(1.2, 10), -10, kSettledTol);
}

// Planar free body, O held by position control, moment control about z with m_D = 0, and a
// constant reaction f_R at the body point R.
double RotationUnderReaction(const Eigen::Vector3d& p_LO, double moment_kp) {
  const RobotModel model = LoadRobot("free2d");
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(3);
  Plant plant(model, q0);
  HybridControllerOptions options = Options(20, 1);
  options.moment_kp = moment_kp;
  options.moment_ki = 0;
  options.kvf_moment = 0;
  HybridController controller(model, options);
  TaskSpecification task;
  task.reference_point.p_LO0 = p_LO;
  task.position.start = p_LO;
  task.sigma_tau = Eigen::Vector3d(1, 1, 0);  // moment control about z
  controller.SetTask(task);
  const Eigen::Vector3d p_LR(0, -0.05, 0), f_R(1, 0, 0);
  Eigen::VectorXd tau(3);
  for (int k = 0; k < 200; ++k) {  // 20 ms: the body turns by a tenth of a radian or so
    const Eigen::Isometry3d X_WL = plant.Pose();
    const Eigen::Vector3d p_WR = X_WL * p_LR;
    Vector6 reading;  // sensor at the body origin, in L: −f_R at R
    reading << X_WL.linear().transpose() * -f_R,
        X_WL.linear().transpose() * (p_WR - X_WL.translation()).cross(-f_R);
    controller.Step(k * kPeriod, plant.q, plant.v, reading, tau);
    plant.Step(tau, plant.ExternalForce(p_LR, f_R));
  }
  return plant.q(2);
}

TEST(HybridController, MomentControlAboutOTurnsTheWayTheMomentAboutOSays) {
  // The partitioning plane of f_R = (1, 0) at R = (0, −0.05) about z is y = −0.05: O above
  // it gives (R − O) × f_R > 0 (counter-clockwise), O below it < 0. The centre of mass (the
  // origin) is above the plane, so O below is the case where the moment about O and the
  // moment about the centre of mass disagree.
  const Eigen::Vector3d above(0, 0.05, 0), below(0, -0.1, 0);
  const Eigen::Vector3d p_LR(0, -0.05, 0), f_R(1, 0, 0);
  EXPECT_GT((p_LR - above).cross(f_R).z(), 0);
  EXPECT_LT((p_LR - below).cross(f_R).z(), 0);
  constexpr double kMomentGain = 10;  // moment feedback about O dominates the free-body term
  EXPECT_GT(RotationUnderReaction(above, kMomentGain), 0);
  EXPECT_LT(RotationUnderReaction(below, kMomentGain), 0);
  // Without moment feedback the law as written (eq. 14) passes the reaction through Λ0⁻¹:
  // the body turns as a free body does, by the moment about its centre of mass (+0.05 N m),
  // wherever O is. This is why the force loop must close on the moment about O.
  EXPECT_GT(RotationUnderReaction(below, 0), 0);
}

TEST(HybridController, NonFiniteInputHoldsTheLastCommandAndLatchesAFault) {
  const RobotModel model = LoadRobot("arm7");
  HybridController controller(model, HybridControllerOptions{});
  TaskSpecification task;
  task.position.start = Eigen::Vector3d(0.4, 0.1, 0.5);
  controller.SetTask(task);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.4), v = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd tau(7), held(7);
  controller.Step(0, q, v, Vector6::Zero(), tau);
  ASSERT_TRUE(tau.allFinite());
  ASSERT_GT(tau.norm(), 0);
  Vector6 bad = Vector6::Zero();
  bad(4) = NAN;
  const HybridStepSummary& s = controller.Step(1e-3, q, v, bad, held);
  EXPECT_EQ(s.fault, HybridFault::kNonFiniteInput);
  EXPECT_TRUE(s.holding);
  EXPECT_EQ(held, tau);
  // Latched: a good input afterwards still holds.
  Eigen::VectorXd q2 = q;
  q2(0) += 0.1;
  controller.Step(2e-3, q2, v, Vector6::Zero(), held);
  EXPECT_EQ(controller.fault(), HybridFault::kNonFiniteInput);
  EXPECT_EQ(held, tau);
  Eigen::VectorXd v_bad = v;
  v_bad(3) = INFINITY;
  controller.Reset();
  controller.Step(3e-3, q2, v_bad, Vector6::Zero(), held);
  EXPECT_EQ(controller.fault(), HybridFault::kNonFiniteInput);
  EXPECT_EQ(held, Eigen::VectorXd::Zero(7));  // after Reset the safe command is zero
  controller.Reset();
  const HybridStepSummary& ok = controller.Step(4e-3, q2, v, Vector6::Zero(), held);
  EXPECT_EQ(ok.fault, HybridFault::kNone);
  EXPECT_NE(held, tau);
}

// Holds the free body still under gravity with a controller whose centre of mass is off by
// `com_error` (in L) and returns the orientation error (rotation vector, rad) after
// `seconds`.
Eigen::Vector3d HoldWithWrongCentreOfMass(const Eigen::Vector3d& com_error, double ki,
                                          double seconds) {
  constexpr double kHoldPeriod = 1e-3;  // s: the static balance needs no finer step
  const MassProperties plant_mass = DefaultFreeBodyMass();
  MassProperties estimate = plant_mass;
  estimate.com += com_error;
  Plant plant(MakeFreeBody(plant_mass), FreeBodyAt(Eigen::Vector3d(0, 0, 0.1)));
  plant.h = kHoldPeriod;
  HybridControllerOptions options = Options(20, 1);
  options.control_period = kHoldPeriod;
  options.ki_position = options.ki_orientation = ki;
  HybridController controller(MakeFreeBody(estimate), options);
  TaskSpecification task;
  task.position.start = Eigen::Vector3d(0, 0, 0.1);  // O at the body origin, held there
  controller.SetTask(task);
  Eigen::VectorXd tau(6);
  Vector6 err = Vector6::Zero();
  const int steps = static_cast<int>(std::lround(seconds / kHoldPeriod));
  for (int k = 0; k < steps; ++k) {
    const HybridStepSummary& s =
        controller.Step(k * kHoldPeriod, plant.q, plant.v, Vector6::Zero(), tau);
    EXPECT_EQ(s.fault, HybridFault::kNone);
    err = s.pose_error;
    plant.Step(tau, Eigen::VectorXd::Zero(6));
  }
  return err.tail<3>();
}

TEST(HybridController, IntegralMotionActionRemovesTheStaticErrorOfAWrongCentreOfMass) {
  // Static balance of eq. 15 with a wrong model: the controller computes the gravity moment
  // about O with its centre of mass p̂_C = p_C + e_c, off by e_c × m g, and Λ̂ F*_m must make up
  // the difference: Λ̂ F*_m = (0, e_c × m g). For a free body the rotational block of Λ̂⁻¹ is
  // Î_cm⁻¹ (a pure moment turns it about its centre of mass), and F*_m = −k_p e when still, so
  // the tilt is e = −Î_cm⁻¹ (e_c × m g) / k_p.
  const MassProperties mass = DefaultFreeBodyMass();
  const Eigen::Vector3d com_error(0.0005, 0, 0);  // m, horizontal: a gravity moment error
  constexpr double kKp = 400;                     // 1/s², Options(20, 1)
  const Eigen::Vector3d gravity_force(0, 0, -9.81 * mass.mass);
  const Eigen::Vector3d expected =
      -mass.inertia_com.inverse() * com_error.cross(gravity_force) / kKp;
  const Eigen::Vector3d without = HoldWithWrongCentreOfMass(com_error, 0, 3);
  EXPECT_LT((without - expected).norm(), 0.02 * expected.norm())
      << without.transpose() << " vs " << expected.transpose();
  // With k_i = 2000/s³ (time constant about k_p / k_i = 0.2 s) the error is gone after 3 s.
  const Eigen::Vector3d with = HoldWithWrongCentreOfMass(com_error, 2000, 3);
  EXPECT_LT(with.norm(), 1e-3 * expected.norm()) << with.transpose();
}

TEST(HybridController, IntegralMotionGainMustKeepTheLoopStable) {
  HybridControllerOptions options = Options(20, 1);  // k_p k_v = 16 000/s³
  std::string why;
  options.ki_position = 15000;
  EXPECT_TRUE(options.IsValid(&why)) << why;
  options.ki_position = 16000;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("ki_position"), std::string::npos) << why;
  options.ki_position = 0;
  options.ki_orientation = 1e6;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("ki_orientation"), std::string::npos) << why;
}

TEST(HybridController, SaturationAndAntiWindup) {
  // The free body at rest in free space, force control along z toward f_D = −10 N: nothing
  // is touched, so the sensed force stays 0 and the error stays −10 N. With max_force 12 N
  // the integrator must stop where the output saturates (k_i ∫ = −2 N), not at its clamp
  // (−5 N); then the output leaves saturation on the first step after the error reverses.
  const RobotModel model = LoadRobot("free");
  HybridControllerOptions options;
  options.control_period = 1e-3;
  options.force_ki = 10;
  options.force_integral_limit = 5;
  options.max_force = 12;
  HybridController controller(model, options);
  TaskSpecification task;
  task.sigma_f = Eigen::Vector3d(1, 1, 0);
  task.force.start = Eigen::Vector3d(0, 0, -10);
  controller.SetTask(task);
  const Eigen::VectorXd q = FreeBodyAt(Eigen::Vector3d::Zero()), v = Eigen::VectorXd::Zero(6);
  const double weight = 9.81;  // p0 of the 1 kg body at its centre, v = 0: μ0 = 0
  Eigen::VectorXd tau(6);
  double active_z = 0;
  for (int k = 0; k < 1000; ++k) {
    const HybridStepSummary& s = controller.Step(k * 1e-3, q, v, Vector6::Zero(), tau);
    active_z = s.command(2) - weight;  // Ω̃ F*_a along z
  }
  EXPECT_NEAR(active_z, -12, 1e-9);
  // Reversal: the sensed force now exceeds the set-point (−20 N sensed, error +10 N).
  Vector6 pushing = Vector6::Zero();
  pushing(2) = -20;
  const HybridStepSummary& s = controller.Step(1.0, q, v, pushing, tau);
  EXPECT_FALSE(s.force_saturated);
  // Integrator at −0.2 N s (its saturation boundary, to within one step of 0.01 N s) plus
  // one step of +0.01 N s: F*_a = −10 + 10 (−0.2 + 0.01) ± 0.1.
  EXPECT_NEAR(s.command(2) - weight, -11.9, 0.1 + 1e-9);

  // Without saturation in the way, the clamp bounds k_i ∫ at the integral limit.
  options.max_force = 1000;
  HybridController clamped(model, options);
  clamped.SetTask(task);
  for (int k = 0; k < 2000; ++k) clamped.Step(k * 1e-3, q, v, Vector6::Zero(), tau);
  EXPECT_TRUE(clamped.Step(2.0, q, v, Vector6::Zero(), tau).integrator_clamped);
  EXPECT_NEAR(clamped.Step(2.001, q, v, Vector6::Zero(), tau).command(2) - weight, -15, 1e-9);

  // Joint torque limits clip every joint and say so.
  HybridControllerOptions limited;
  limited.max_joint_torque = VectorX::Constant(6, 3.0);
  HybridController small(model, limited);
  small.SetTask(TaskSpecification{});  // hold the origin: the weight needs 9.81 N along z
  const HybridStepSummary& t = small.Step(0, q, v, Vector6::Zero(), tau);
  EXPECT_TRUE(t.torque_saturated);
  EXPECT_LE(tau.cwiseAbs().maxCoeff(), 3.0);
}

TEST(HybridController, RedundantArmPostureDoesNotDisturbTheTask) {
  // arm7 with a strong posture term: the commanded task-space acceleration of the plant
  // (perfect model) equals Ω F*_m of the law with or without it.
  const RobotModel model = LoadRobot("arm7");
  RobotData data = MakeData(model);
  Eigen::VectorXd q(7), v(7);
  q << 0.1, -0.4, 0.2, -1.8, 0.3, 1.5, 0.2;
  v << 0.2, -0.1, 0.3, 0.1, -0.2, 0.1, 0.05;
  TaskSpecification task;
  task.position.start = Eigen::Vector3d(0.35, 0.05, 0.55);
  Eigen::VectorXd task_acc[2];
  for (int with_posture = 0; with_posture < 2; ++with_posture) {
    HybridControllerOptions options;
    options.posture_kv = with_posture ? 30 : 0;
    options.posture_kp = with_posture ? 100 : 0;
    if (with_posture) options.posture = VectorX::Zero(7);
    HybridController controller(model, options);
    controller.SetTask(task);
    Eigen::VectorXd tau(7);
    controller.Step(0, q, v, Vector6::Zero(), tau);
    CalcJointSpaceModel(model, q, v, data);
    const Eigen::VectorXd vdot =
        Eigen::MatrixXd(data.mass_matrix)
            .llt()
            .solve(tau - Eigen::VectorXd(data.bias) - Eigen::VectorXd(data.gravity));
    const OperationalSpaceModel& os = controller.operational_space();
    task_acc[with_posture] = Eigen::MatrixXd(os.J) * vdot + Eigen::VectorXd(os.jdot_v);
  }
  EXPECT_LT((task_acc[1] - task_acc[0]).cwiseAbs().maxCoeff(),
            1e-9 * std::max(1.0, task_acc[0].cwiseAbs().maxCoeff()));
}

TEST(HybridController, StepEqualsTheLawWrittenWithTheFormedModel) {
  // Step applies Λ0 through its factor (OperationalSpaceModel::form_lambda = false);
  // eq. 14 and the null-space posture written here with the formed Λ0, μ0, p0 that
  // operational_space() publishes give the same Γ to rounding, at random states and on a sweep
  // into the PUMA wrist singularity (the damped factor). No integral or proportional wrench
  // feedback, so F*_a = w_D and every term is read from the published model and set-point.
  constexpr double kSameLawTol = 1e-12;  // one factor, two orders of the roundings
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> angle(-2.5, 2.5), rate(-1.0, 1.0);
  int near_singular = 0;
  for (const char* robot : {"puma560", "arm7", "planar3r", "free", "free2d"}) {
    const RobotModel model = LoadRobot(robot);
    HybridControllerOptions options;
    options.force_ki = options.moment_ki = 0;
    if (model.kind == RobotKind::kTree) {
      options.posture = VectorX::Constant(model.nq, 0.1);
      options.posture_kp = 10;
    }
    HybridController controller(model, options);
    TaskSpecification task;
    task.reference_point.p_LO0 = Eigen::Vector3d(0.01, 0.02, model.planar ? 0.0 : 0.05);
    task.force_frame.kind = FrameRule::Kind::kObjectFixed;
    task.sigma_f = Eigen::Vector3d(1, 0, 1);
    task.sigma_tau = Eigen::Vector3d(1, 1, model.planar ? 1 : 0);
    task.position.start = Eigen::Vector3d(0.3, 0.1, model.planar ? 0.0 : 0.4);
    task.force.start = Eigen::Vector3d(0, 2, 0);
    controller.SetTask(task);
    for (int k = 0; k < 60; ++k) {
      Eigen::VectorXd q(model.nq), v(model.nv), tau(model.nv);
      for (int i = 0; i < model.nq; ++i) q(i) = angle(rng);
      if (model.kind == RobotKind::kFreeBody) q.tail<4>().normalize();
      for (int i = 0; i < model.nv; ++i) v(i) = rate(rng);
      if (std::string(robot) == "puma560" && k >= 30) q(4) = std::pow(0.6, k - 30);
      const HybridStepSummary& s = controller.Step(k * 1e-3, q, v, Vector6::Zero(), tau);
      ASSERT_EQ(s.fault, HybridFault::kNone) << robot;
      if (s.near_singular) ++near_singular;
      const OperationalSpaceModel& os = controller.operational_space();
      const TaskSetpoint& sp = controller.setpoint();
      // The rotation error against Eigen's log map (through a quaternion): random poses
      // reach every angle up to π, on both sides of the controller's switch at 120°.
      const Eigen::Matrix3d R_WL = CalcLinkPose(model, controller.data(), model.tip_frame).linear();
      const Eigen::AngleAxisd log(Eigen::Matrix3d(R_WL * sp.R_WLd.transpose()));
      EXPECT_LT((s.pose_error.tail<3>() - log.angle() * log.axis()).norm(), kSameLawTol)
          << robot << " " << k;
      const int m = os.dim;
      auto rows = [m](const Vector6& x) -> Eigen::VectorXd {
        if (m == 6) return x;
        return Eigen::Vector3d(x(0), x(1), x(5));
      };
      auto block = [m](const Matrix6& x) -> Eigen::MatrixXd {
        if (m == 6) return x;
        return PlanarBlock(x);
      };
      Vector6 xdot = Vector6::Zero();
      if (m == 6) {
        xdot = os.twist;
      } else {
        xdot << os.twist(0), os.twist(1), 0, 0, 0, os.twist(2);
      }
      Vector6 fm, fa, fs;
      fm << sp.position.acceleration - options.kp_position * s.pose_error.head<3>() -
                options.kv_position * (xdot.head<3>() - sp.position.rate),
          sp.alpha_d - options.kp_orientation * s.pose_error.tail<3>() -
              options.kv_orientation * (xdot.tail<3>() - sp.w_d);
      fa << sp.f_D, sp.m_D;
      fs << -options.kvf_force * xdot.head<3>(), -options.kvf_moment * xdot.tail<3>();
      const Eigen::MatrixXd lambda = os.lambda, J = os.J;
      const Eigen::VectorXd F = lambda * (block(sp.omega) * rows(fm)) +
                                block(sp.omega_tilde) * (rows(fa) + lambda * rows(fs)) +
                                Eigen::VectorXd(os.mu) + Eigen::VectorXd(os.p);
      Eigen::VectorXd expected = J.transpose() * F;
      // Rounding in Γ is relative to the sizes of its terms, not to Γ: near a singularity a
      // large F along the direction J0ᵀ nearly annihilates gives a small Γ.
      Eigen::VectorXd terms = J.cwiseAbs().transpose() * F.cwiseAbs();
      if (model.kind == RobotKind::kTree && model.nv > m) {
        const Eigen::VectorXd qdd0 =
            -options.posture_kv * v - options.posture_kp * (q - Eigen::VectorXd(options.posture));
        const Eigen::MatrixXd A = controller.data().mass_matrix;
        const Eigen::VectorXd task = lambda * (J * qdd0);
        expected += A * qdd0 - J.transpose() * task;
        terms += A.cwiseAbs() * qdd0.cwiseAbs() + J.cwiseAbs().transpose() * task.cwiseAbs();
      }
      const double scale = std::max(1.0, terms.maxCoeff());
      EXPECT_LT((tau - expected).cwiseAbs().maxCoeff() / scale, kSameLawTol) << robot << " " << k;
      EXPECT_LT((s.command - F).cwiseAbs().maxCoeff() / std::max(1.0, F.cwiseAbs().maxCoeff()),
                kSameLawTol)
          << robot << " " << k;
    }
  }
  EXPECT_GT(near_singular, 5);  // the sweep reaches the damped factor
}

TEST(HybridController, PublishedModelBelongsToTheLastStep) {
  // operational_space() forms the model on demand: before any Step it is the empty model
  // (no kinematics to read), and options replaced after a Step do not leak into the model of
  // that Step (SetOptions forms it first, with the options the Step ran with).
  const RobotModel model = LoadRobot("puma560");
  HybridController controller(model, HybridControllerOptions{});
  EXPECT_EQ(controller.operational_space().lambda, TaskMatrix::Zero(6, 6));
  controller.SetOptions(HybridControllerOptions{});  // before any Step: nothing to form
  controller.SetTask(TaskSpecification{});
  Eigen::VectorXd q(6), v(6), tau(6);
  q << 0.3, -0.5, 0.8, 0.4, 1e-4, -0.2;  // near the wrist singularity: the damping acts
  v.setConstant(0.2);
  controller.Step(0, q, v, Vector6::Zero(), tau);
  HybridControllerOptions other;
  other.operational_space.pivot_threshold = 1e-2;  // a different damping
  HybridController reference(model, HybridControllerOptions{});
  reference.SetTask(TaskSpecification{});
  reference.Step(0, q, v, Vector6::Zero(), tau);
  controller.SetOptions(other);
  EXPECT_EQ(controller.operational_space().lambda, reference.operational_space().lambda);
  EXPECT_EQ(controller.operational_space().mu, reference.operational_space().mu);
}

TEST(HybridController, InvalidOptionsAndInputsThrow) {
  const RobotModel model = LoadRobot("puma560");
  HybridControllerOptions bad;
  bad.control_period = 0;
  EXPECT_THROW(HybridController(model, bad), std::invalid_argument);
  bad = HybridControllerOptions{};
  bad.kp_position = -1;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("kp_position"), std::string::npos);
  bad = HybridControllerOptions{};
  bad.max_joint_torque = VectorX::Constant(3, 1.0);
  EXPECT_THROW(HybridController(model, bad), std::invalid_argument);
  HybridController controller(model, HybridControllerOptions{});
  Eigen::VectorXd tau(6);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(controller.Step(0, q, q, Vector6::Zero(), tau), std::invalid_argument);  // no task
  controller.SetTask(TaskSpecification{});
  EXPECT_THROW(controller.Step(0, Eigen::VectorXd::Zero(5), q, Vector6::Zero(), tau),
               std::invalid_argument);
  TaskSpecification task;
  task.sigma_tau(0) = 2;
  EXPECT_THROW(controller.SetTask(task), std::invalid_argument);
}

}  // namespace
}  // namespace finemotion::control
