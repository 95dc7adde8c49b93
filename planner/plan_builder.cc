#include "planner/plan_builder.h"

#include <cmath>
#include <utility>

#include "geometry/demand.h"

namespace finemotion::planner {
namespace {

// Damping of force-controlled directions while pressing (1/s): the value the hand-written
// plans of data/plans/ were tuned with in the simulator (docs/control.md, "Damping in
// force-controlled directions").
constexpr double kPressDamping = 400;
constexpr double kStiffKp = 10000;  // 1/s²
constexpr double kStiffKv = 200;    // 1/s: 2 √kStiffKp, critical damping

control::Guard WithNext(control::Guard guard, std::string next, control::FailureReason reason) {
  FM_DEMAND((next == control::kFailureTarget) == (reason != control::FailureReason::kNone),
            "a guard names a failure reason iff it leads to failure");
  guard.next = std::move(next);
  guard.reason = reason;
  return guard;
}

}  // namespace

control::Plan StartPlan(const io::Task& task, std::string_view strategy) {
  control::Plan plan;
  plan.strategy = std::string(strategy);
  plan.task.kind = task.kind;
  plan.task.dimension = task.dimension;
  plan.task.peg = task.peg;
  plan.task.hole = task.hole;
  plan.task.base = task.base;
  plan.task.friction = task.friction;
  plan.task.source = task.source;
  if (task.kind == io::TaskKind::kPegInHole) {
    plan.success.depth = task.success.depth;
    plan.success.tilt = task.success.tilt;
  } else {
    plan.success.sliding = task.success.sliding;
    plan.success.flush_tilt = task.success.flush_tilt;
  }
  plan.limits.force = task.limits.force;
  plan.limits.moment = task.limits.moment;
  plan.limits.time = task.limits.time;
  plan.controller.rate_hz = task.controller.rate;
  plan.controller.gains = task.controller.gains;
  return plan;
}

Eigen::Vector3d Up(const io::Task& task) {
  return task.dimension == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
}

control::Guard ForceGuard(const Eigen::Vector3d& axis, double above, double dwell, std::string next,
                          control::FailureReason reason) {
  control::Guard g;
  g.kind = control::Guard::Kind::kForce;
  g.axis = axis;
  g.comparison = control::Guard::Comparison::kAbove;
  g.threshold = above;
  g.dwell = dwell;
  return WithNext(g, std::move(next), reason);
}

control::Guard DisplacementGuard(const Eigen::Vector3d& axis, double distance, std::string next,
                                 control::FailureReason reason) {
  control::Guard g;
  g.kind = control::Guard::Kind::kDisplacement;
  g.axis = axis;
  g.distance = distance;
  return WithNext(g, std::move(next), reason);
}

control::Guard RotationGuard(const Eigen::Vector3d& axis, double angle, std::string next,
                             control::FailureReason reason) {
  control::Guard g;
  g.kind = control::Guard::Kind::kRotation;
  g.axis = axis;
  g.angle = angle;
  return WithNext(g, std::move(next), reason);
}

control::Guard ZeroMomentGuard(double tolerance, double dwell, std::string next) {
  control::Guard g;
  g.kind = control::Guard::Kind::kZeroMoment;
  g.has_axis = false;
  g.tolerance = tolerance;
  g.dwell = dwell;
  return WithNext(g, std::move(next), control::FailureReason::kNone);
}

control::Guard ContactStateGuard(std::string_view state, double dwell, std::string next,
                                 control::FailureReason reason) {
  control::Guard g;
  g.kind = control::Guard::Kind::kContactState;
  g.state = std::string(state);
  g.dwell = dwell;
  return WithNext(g, std::move(next), reason);
}

control::Guard TimeoutGuard(double after, std::string next, control::FailureReason reason) {
  control::Guard g;
  g.kind = control::Guard::Kind::kTimeout;
  g.after = after;
  return WithNext(g, std::move(next), reason);
}

Eigen::Matrix3d RotationZ(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

control::ControllerGains PressGains(const control::Plan& plan) {
  control::ControllerGains gains = plan.controller.gains;
  gains.force_ki = 0;
  gains.kvf_force = kPressDamping;
  return gains;
}

control::ControllerGains StiffPressGains(const control::Plan& plan) {
  control::ControllerGains gains = PressGains(plan);
  gains.kp_position = gains.kp_orientation = kStiffKp;
  gains.kv_position = gains.kv_orientation = kStiffKv;
  return gains;
}

control::Phase ApproachPhase(const Section& s, const Eigen::Vector2d& bottom, double tilt,
                             const std::string& next) {
  control::Phase approach;
  approach.name = "approach";
  approach.spec.position.start = s.Point(bottom.x(), bottom.y());
  approach.spec.orientation.R_WL_start = s.Tilt(tilt);
  approach.guards = {
      ForceGuard(-s.up, kUnexpectedContact, 0.01, "failure", control::FailureReason::kMissed),
      TimeoutGuard(kApproachTime, next)};
  return approach;
}

control::Phase PressPhase(std::string name, const Eigen::Vector3d& sigma_f,
                          const Eigen::Vector3d& force, const control::Plan& plan) {
  control::Phase phase;
  phase.name = std::move(name);
  phase.spec.sigma_f = sigma_f;
  phase.position_relative = true;
  phase.orientation_from_current = true;
  phase.spec.force.start = force;
  phase.gains = PressGains(plan);
  return phase;
}

control::Phase CompliantInsertPhase(const Section& s, const control::Plan& plan, double distance,
                                    double timeout) {
  control::Phase insert;
  insert.name = "insert";
  insert.spec.sigma_f = s.SigmaF(0, 0, s.dimension == 2 ? 1 : 0);
  insert.spec.sigma_tau = s.SigmaTau(0, 0, 1);
  insert.orientation_from_current = true;
  insert.spec.force.start = -kInsertPush * s.up;
  control::ControllerGains press = PressGains(plan);
  press.moment_ki = 0;
  press.kvf_moment = kPressDamping;
  insert.gains = press;
  insert.guards = {DisplacementGuard(-s.up, distance, "success"),
                   TimeoutGuard(timeout, "failure", control::FailureReason::kJammed)};
  return insert;
}

}  // namespace finemotion::planner
