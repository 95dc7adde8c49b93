// The plan executor on a test-local plant: the free object (control::MakeFreeBody) with a
// perfect model, integrated at 10 kHz under the held torques, above a spring floor z = 0
// that pushes its origin up; the sensor reads the wrench the object exerts on the floor.
// Each test checks the executor against what the plan and the plant imply: the phase order,
// the time a guard must fire at (a dwell, a minimum-jerk half-way point, a time limit), the
// force balance on the floor, and the limits and faults that end a run.

#include "control/plan_executor.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "control/robot_dynamics.h"

namespace finemotion::control {
namespace {

constexpr double kPlantStep = 1e-4;      // s: ten plant steps per control period
constexpr double kFloorStiffness = 2e4;  // N/m
constexpr double kFloorDamping = 50;     // N s/m: the floor does not ring

MassProperties TestMass() {
  MassProperties m;
  m.mass = 0.5;
  m.com = Eigen::Vector3d(0, 0, 0.03);
  m.inertia_com = Eigen::Vector3d(2e-4, 2e-4, 1e-4).asDiagonal();
  return m;
}

class FloorPlant final : public Plant {
 public:
  explicit FloorPlant(const Eigen::Vector3d& p0)
      : model_(MakeFreeBody(TestMass())), data_(MakeData(model_)), q_(7), v_(6) {
    q_ << p0, 1, 0, 0, 0;
    v_.setZero();
  }
  void Read(PlantReading& r) override {
    r.time = time_;
    r.q = q_;
    r.v = v_;
    const Eigen::Vector3d f_floor = FloorForce();  // on the object, at its origin
    CalcForwardKinematics(model_, q_, data_);
    const Eigen::Matrix3d R_WL = CalcLinkPose(model_, data_, model_.tip_frame).linear();
    r.wrench_S << R_WL.transpose() * -f_floor, Eigen::Vector3d::Zero();
    if (nan_at_ >= 0 && time_ >= nan_at_) r.q(0) = std::numeric_limits<double>::quiet_NaN();
    r.contact_state = q_(2) < 0 ? "one_point" : "none";
  }
  void Advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) override {
    const int steps = static_cast<int>(std::lround(period / kPlantStep));
    for (int k = 0; k < steps; ++k) {
      CalcJointSpaceModel(model_, q_, v_, data_);
      Eigen::VectorXd ext = Eigen::VectorXd::Zero(6);
      ext.head<3>() = FloorForce();  // at the body origin: no moment
      const Eigen::MatrixXd A = data_.mass_matrix;
      const Eigen::VectorXd vdot =
          A.llt().solve(Eigen::VectorXd(tau) + ext - Eigen::VectorXd(data_.bias) -
                        Eigen::VectorXd(data_.gravity));
      v_ += kPlantStep * vdot;
      Eigen::VectorXd next(7);
      IntegrateConfiguration(model_, q_, v_, kPlantStep, next);
      q_ = next;
    }
    time_ += period;
  }
  Eigen::Vector3d FloorForce() const {
    if (q_(2) >= 0) return Eigen::Vector3d::Zero();
    return Eigen::Vector3d(0, 0, std::max(0.0, -kFloorStiffness * q_(2) - kFloorDamping * v_(2)));
  }
  const RobotModel& model() const { return model_; }
  const Eigen::VectorXd& q() const { return q_; }
  void InjectNanAt(double t) { nan_at_ = t; }

 private:
  RobotModel model_;
  RobotData data_;
  Eigen::VectorXd q_, v_;
  double time_ = 0;
  double nan_at_ = -1;
};

Guard Timeout(double after, std::string next, FailureReason reason = FailureReason::kNone) {
  Guard g;
  g.kind = Guard::Kind::kTimeout;
  g.after = after;
  g.next = std::move(next);
  g.reason = reason;
  return g;
}

Plan BasePlan() {
  Plan plan;
  plan.strategy = "test";
  plan.task.dimension = 3;
  plan.limits.force = 50;
  plan.limits.moment = 5;
  plan.limits.time = 10;
  return plan;
}

Phase Hold(std::string name, const Eigen::Vector3d& p) {
  Phase phase;
  phase.name = std::move(name);
  phase.spec.position.start = p;
  return phase;
}

// Down onto the floor under force control (2 N), x, y and the orientation held.
Phase Descend(double f_down) {
  Phase phase;
  phase.name = "descend";
  phase.spec.sigma_f = Eigen::Vector3d(1, 1, 0);
  phase.position_relative = true;
  phase.orientation_from_current = true;
  phase.spec.force.start = Eigen::Vector3d(0, 0, -f_down);
  ControllerGains gains;
  gains.force_ki = 0;
  gains.kvf_force = 100;
  phase.gains = gains;
  return phase;
}

TEST(PlanExecutor, PhasesRunInOrderAndAForceGuardWaitsForItsDwell) {
  Plan plan = BasePlan();
  Phase hover = Hold("hover", Eigen::Vector3d(0, 0, 0.01));
  hover.guards = {Timeout(0.3, "descend")};
  Phase descend = Descend(2.0);
  Guard touch;
  touch.kind = Guard::Kind::kForce;
  touch.axis = Eigen::Vector3d(0, 0, -1);
  touch.threshold = 1.0;
  touch.dwell = 0.05;
  touch.next = "press";
  descend.guards = {touch, Timeout(3, "failure", FailureReason::kMissed)};
  Phase press = Descend(2.0);
  press.name = "press";
  press.guards = {Timeout(0.5, "success")};
  plan.phases = {hover, descend, press};

  FloorPlant plant(Eigen::Vector3d(0, 0, 0.01));
  PlanExecutor executor(plan, plant.model(), HybridControllerOptions());
  double first_above = -1;  // the first control step whose sensed force exceeded 1 N
  const ExecutionResult& result =
      RunPlan(executor, plant, [&](const PlantReading& r, const VectorX&) {
        if (first_above < 0 && executor.phase() == 1 && -r.wrench_S(2) > 1.0) {
          first_above = r.time;
        }
      });
  ASSERT_EQ(result.status, ExecutionStatus::kSucceeded) << result.detail;
  ASSERT_EQ(result.phases.size(), 3u);
  EXPECT_EQ(result.phases[0].phase, 0);
  EXPECT_EQ(result.phases[1].phase, 1);
  EXPECT_EQ(result.phases[2].phase, 2);
  const double period = executor.period();
  EXPECT_NEAR(result.phases[0].end, 0.3, period + 1e-12);
  EXPECT_EQ(result.phases[1].guard, 0);
  ASSERT_GT(first_above, 0);
  // The force guard fires once its condition has held for the dwell, not before.
  EXPECT_GE(result.phases[1].end, first_above + 0.05 - 1e-9);
  EXPECT_LE(result.phases[1].end, first_above + 0.05 + period + 1e-9);
  EXPECT_NEAR(result.phases[2].end - result.phases[2].start, 0.5, period + 1e-12);
  // Force control against the floor: the object presses with f_D = 2 N at rest.
  EXPECT_NEAR(kFloorStiffness * -plant.q()(2), 2.0, 0.02);
  EXPECT_GE(result.max_force, 2.0 - 0.02);  // the impact overshoots the set-point
}

TEST(PlanExecutor, RelativeSetPointsAnchorAtPhaseEntryAndDisplacementGuardsFire) {
  Plan plan = BasePlan();
  Phase move;
  move.name = "move";
  move.position_relative = true;
  move.orientation_from_current = true;
  move.spec.position.kind = VectorTrajectory::Kind::kMinimumJerk;
  move.spec.position.end = Eigen::Vector3d(0.02, 0, 0);
  move.spec.position.duration = 0.5;
  Guard half;
  half.kind = Guard::Kind::kDisplacement;
  half.axis = Eigen::Vector3d(1, 0, 0);
  half.distance = 0.01;
  half.next = "success";
  move.guards = {half, Timeout(2, "failure", FailureReason::kTimeout)};
  plan.phases = {move};
  const Eigen::Vector3d start(0.1, 0.2, 0.3);
  FloorPlant plant(start);
  PlanExecutor executor(plan, plant.model(), HybridControllerOptions());
  const ExecutionResult& result = RunPlan(executor, plant);
  ASSERT_EQ(result.status, ExecutionStatus::kSucceeded) << result.detail;
  // Half of a minimum-jerk segment is reached at half its duration; the tracking of eq. 15
  // with a perfect model and the acceleration feed-forward lags by a few milliseconds.
  EXPECT_NEAR(result.time, 0.25, 0.02);
  EXPECT_NEAR(plant.q()(0), start.x() + 0.01, 1e-3);
  EXPECT_NEAR(plant.q()(1), start.y(), 1e-4);
  EXPECT_NEAR(plant.q()(2), start.z(), 1e-4);
}

TEST(PlanExecutor, RotationGuardMeasuresTheTurnSincePhaseEntry) {
  Plan plan = BasePlan();
  Phase turn;
  turn.name = "turn";
  turn.position_relative = true;
  turn.orientation_from_current = true;
  turn.spec.orientation.rotation.kind = VectorTrajectory::Kind::kMinimumJerk;
  turn.spec.orientation.rotation.end = Eigen::Vector3d(0, 0, -0.4);
  turn.spec.orientation.rotation.duration = 0.5;
  Guard quarter;
  quarter.kind = Guard::Kind::kRotation;
  quarter.axis = Eigen::Vector3d(0, 0, 1);
  quarter.angle = -0.2;
  quarter.next = "success";
  turn.guards = {quarter, Timeout(2, "failure", FailureReason::kTimeout)};
  plan.phases = {turn};
  FloorPlant plant(Eigen::Vector3d(0, 0, 0.3));
  PlanExecutor executor(plan, plant.model(), HybridControllerOptions());
  const ExecutionResult& result = RunPlan(executor, plant);
  ASSERT_EQ(result.status, ExecutionStatus::kSucceeded) << result.detail;
  EXPECT_NEAR(result.time, 0.25, 0.02);
}

TEST(PlanExecutor, LimitsEndTheRunWhateverTheGuardsSay) {
  {  // Pressing 5 N on the floor with a 3 N limit.
    Plan plan = BasePlan();
    plan.limits.force = 3;
    Phase descend = Descend(5.0);
    descend.guards = {Timeout(3, "success")};
    plan.phases = {descend};
    FloorPlant plant(Eigen::Vector3d(0, 0, 0.001));
    PlanExecutor executor(plan, plant.model(), HybridControllerOptions());
    const ExecutionResult& result = RunPlan(executor, plant);
    EXPECT_EQ(result.status, ExecutionStatus::kFailed);
    EXPECT_EQ(result.reason, FailureReason::kForceLimit);
    EXPECT_EQ(result.phases.back().guard, -1);
    EXPECT_GT(result.max_force, 3);
  }
  {  // The plan's total time.
    Plan plan = BasePlan();
    plan.limits.time = 0.2;
    Phase hold = Hold("hold", Eigen::Vector3d(0, 0, 0.1));
    hold.guards = {Timeout(1, "success")};
    plan.phases = {hold};
    FloorPlant plant(Eigen::Vector3d(0, 0, 0.1));
    PlanExecutor executor(plan, plant.model(), HybridControllerOptions());
    const ExecutionResult& result = RunPlan(executor, plant);
    EXPECT_EQ(result.status, ExecutionStatus::kFailed);
    EXPECT_EQ(result.reason, FailureReason::kTimeout);
    EXPECT_NEAR(result.time, 0.2, executor.period() + 1e-12);
  }
}

TEST(PlanExecutor, NonFiniteStateEndsTheRunAsUnstableWithFiniteTorques) {
  Plan plan = BasePlan();
  Phase hold = Hold("hold", Eigen::Vector3d(0, 0, 0.1));
  hold.guards = {Timeout(1, "success")};
  plan.phases = {hold};
  FloorPlant plant(Eigen::Vector3d(0, 0, 0.1));
  plant.InjectNanAt(0.05);
  PlanExecutor executor(plan, plant.model(), HybridControllerOptions());
  bool torques_finite = true;
  const ExecutionResult& result =
      RunPlan(executor, plant, [&](const PlantReading&, const VectorX& tau) {
        torques_finite = torques_finite && tau.allFinite();
      });
  EXPECT_EQ(result.status, ExecutionStatus::kFailed);
  EXPECT_EQ(result.reason, FailureReason::kUnstable);
  EXPECT_EQ(result.fault, HybridFault::kNonFiniteInput);
  EXPECT_TRUE(torques_finite);
  EXPECT_NEAR(result.time, 0.05, executor.period() + 1e-12);
}

TEST(PlanExecutor, RejectsPlansItCannotRun) {
  const RobotModel model = MakeFreeBody(TestMass());
  Plan empty = BasePlan();
  EXPECT_THROW(PlanExecutor(empty, model, HybridControllerOptions()), std::invalid_argument);
  Plan unknown = BasePlan();
  Phase a = Hold("a", Eigen::Vector3d::Zero());
  a.guards = {Timeout(1, "b")};
  unknown.phases = {a};
  EXPECT_THROW(PlanExecutor(unknown, model, HybridControllerOptions()), std::invalid_argument);
  Plan no_guard = BasePlan();
  no_guard.phases = {Hold("a", Eigen::Vector3d::Zero())};
  EXPECT_THROW(PlanExecutor(no_guard, model, HybridControllerOptions()), std::invalid_argument);
}

}  // namespace
}  // namespace finemotion::control
