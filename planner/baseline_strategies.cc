// Baselines (never chosen by auto): what users compare a planned strategy with. None comes
// with a guarantee; their certificates say what they cover (kind "coverage") or "none".

#include <cmath>
#include <numbers>
#include <sstream>

#include "planner/entry_analysis.h"
#include "planner/plan_builder.h"
#include "planner/section.h"
#include "planner/strategies.h"

namespace finemotion::planner::detail {
namespace {

constexpr double kApproachHeight = kUprightApproachHeight;
constexpr double kDescendSpeed = 0.005;      // m/s
constexpr double kJamForce = 5.0;            // N: position control pressing this hard is stuck
constexpr double kCompliantKp = 50;          // 1/s²: an RCC-like soft spring (7 rad/s)
constexpr double kSpringOvertravel = 0.002;  // m
constexpr double kCompliantKv = 14;          // 1/s: about critical damping of kCompliantKp
constexpr double kSpiralSpeed = 0.002;       // m/s along the spiral
constexpr double kSpiralStep = std::numbers::pi / 6;  // rad of spiral per segment (phase)
constexpr int kMaxSpiralPhases = 2000;

control::Phase Approach(const Section& s, const std::string& next) {
  return ApproachPhase(s, Eigen::Vector2d(0, kApproachHeight), 0, next);
}

PlanResult Planned(std::string_view name, control::Plan plan, Certificate cert,
                   std::string summary) {
  PlanResult result;
  result.status = PlanStatus::kPlanned;
  result.strategy = std::string(name);
  result.plan = std::move(plan);
  result.certificate = std::move(cert);
  result.summary = std::move(summary);
  return result;
}

Certificate NoGuarantee(std::string why) {
  Certificate cert;
  cert.kind = "none";
  cert.quantity = std::move(why);
  cert.unit = "";
  cert.guaranteed = false;
  cert.nominal_choice = "not applicable";
  return cert;
}

}  // namespace

PlanResult PlanPositionOnly(const io::Task& task, const PlanOptions& /*options*/) {
  constexpr std::string_view kName = "position_only";
  if (task.kind != io::TaskKind::kPegInHole) {
    return NotPlanned(PlanStatus::kInvalidTask, kName, "position_only needs a peg_in_hole task");
  }
  const Section s = SectionOf(task);
  control::Plan plan = StartPlan(task, kName);
  control::Phase descend;
  descend.name = "descend";
  descend.spec.position.kind = control::VectorTrajectory::Kind::kLinear;
  descend.spec.position.velocity = -kDescendSpeed * s.up;
  const double distance = kApproachHeight + plan.success.depth;
  descend.spec.position.duration = distance / kDescendSpeed;
  descend.position_relative = true;
  descend.orientation_from_current = true;
  descend.guards = {
      DisplacementGuard(-s.up, distance, "success"),
      ForceGuard(-s.up, kJamForce, 0.01, "failure", control::FailureReason::kJammed),
      TimeoutGuard(distance / kDescendSpeed + 1, "failure", control::FailureReason::kJammed)};
  plan.phases = {Approach(s, "descend"), descend};
  return Planned(kName, std::move(plan),
                 NoGuarantee("straight down on the nominal axis: enters only when the offset is "
                             "within the direct window"),
                 "Position only: descend on the nominal axis at 5 mm/s to the success depth; "
                 "stops (jammed) if it presses harder than 5 N.");
}

PlanResult PlanPassiveCompliance(const io::Task& task, const PlanOptions& /*options*/) {
  constexpr std::string_view kName = "passive_compliance";
  if (task.kind != io::TaskKind::kPegInHole) {
    return NotPlanned(PlanStatus::kInvalidTask, kName,
                      "passive_compliance needs a peg_in_hole task");
  }
  const Section s = SectionOf(task);
  control::Plan plan = StartPlan(task, kName);
  control::Phase comply;
  comply.name = "comply";
  comply.spec.reference_point.kind = control::ReferencePointRule::Kind::kObjectFixed;
  comply.spec.position.kind = control::VectorTrajectory::Kind::kLinear;
  comply.spec.position.velocity = -kDescendSpeed * s.up;
  const double distance = kApproachHeight + plan.success.depth;
  // The spring's rest point runs past the success depth, so it keeps pressing there.
  comply.spec.position.duration = (distance + kSpringOvertravel) / kDescendSpeed;
  comply.position_relative = true;
  comply.orientation_from_current = true;
  control::ControllerGains soft = plan.controller.gains;
  soft.kp_position = soft.kp_orientation = kCompliantKp;
  soft.kv_position = soft.kv_orientation = kCompliantKv;
  comply.gains = soft;
  comply.guards = {
      DisplacementGuard(-s.up, distance, "success"),
      TimeoutGuard(distance / kDescendSpeed + 3, "failure", control::FailureReason::kJammed)};
  plan.phases = {Approach(s, "comply"), comply};
  return Planned(kName, std::move(plan),
                 NoGuarantee("a remote centre compliance at the peg's tip (m_D = 0): succeeds "
                             "when the contact forces steer the soft spring into the bore"),
                 "Passive compliance (an RCC): a soft spring (7 rad/s) about the compliance "
                 "centre at the peg's bottom centre, its rest point descending at 5 mm/s; no "
                 "force or moment is commanded.");
}

PlanResult PlanSpiralSearch(const io::Task& task, const PlanOptions& /*options*/) {
  constexpr std::string_view kName = "spiral_search";
  if (task.kind != io::TaskKind::kPegInHole) {
    return NotPlanned(PlanStatus::kInvalidTask, kName, "spiral_search needs a peg_in_hole task");
  }
  const EntryAnalysis a = AnalyzeEntry(task);
  const Section s = SectionOf(task);
  // An upright tip drops in within the radial clearance of the axis (plus a chamfer's
  // width); successive turns a pitch apart then leave no gap wider than the capture.
  const double capture = a.radial_clearance + (a.chamfer.has_value() ? a.chamfer->width : 0.0);
  const double pitch = 1.8 * capture;  // 10 % overlap between turns
  const double extent = a.position_uncertainty + capture;
  control::Plan plan = StartPlan(task, kName);

  control::Phase descend = PressPhase("descend", s.SigmaF(1, 0, 1), -kPress * s.up, plan);
  descend.guards = {DisplacementGuard(-s.up, kApproachHeight + kDropDepth, "insert"),
                    ForceGuard(-s.up, 6 * kTouch, 0.02, "spiral_0"),
                    TimeoutGuard(kDescendTimeout, "failure", control::FailureReason::kMissed)};

  // The spiral's points: ρ = pitch θ / 2π in 3D; in 2D a sweep whose amplitude grows by a
  // pitch each half cycle (the planar spiral).
  std::vector<Eigen::Vector2d> points;  // (across, out of section)
  for (int k = 0;; ++k) {
    double rho = 0;
    if (s.dimension == 3) {
      const double theta = k * kSpiralStep;
      rho = pitch * theta / (2 * std::numbers::pi);
      points.emplace_back(rho * std::cos(theta), rho * std::sin(theta));
    } else {
      rho = 0.5 * pitch * k;  // 0, +p/2, −p, +3p/2, …: each sweep a pitch wider
      points.emplace_back(k % 2 == 1 ? rho : -rho, 0);
    }
    if (rho > extent) break;
    if (static_cast<int>(points.size()) > kMaxSpiralPhases) {
      std::ostringstream why;
      why << "covering " << extent * 1e3 << " mm with a pitch of " << pitch * 1e6
          << " um needs more than " << kMaxSpiralPhases << " segments";
      return NotPlanned(PlanStatus::kInfeasible, kName, why.str());
    }
  }
  auto to_w = [&](const Eigen::Vector2d& p) {
    return s.dimension == 3 ? Eigen::Vector3d(p.x(), p.y(), 0) : Eigen::Vector3d(p.x(), 0, 0);
  };
  std::vector<control::Phase> spiral;
  double total_time = 0;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    control::Phase seg;
    seg.name = "spiral_" + std::to_string(k);
    seg.spec.sigma_f = descend.spec.sigma_f;
    seg.orientation_from_current = true;
    seg.spec.force.start = -kPress * s.up;
    const Eigen::Vector3d from = to_w(points[k]), to = to_w(points[k + 1]);
    const double length = (to - from).norm();
    const double duration = std::max(length / kSpiralSpeed, 0.01);
    total_time += duration;
    seg.spec.position.kind = control::VectorTrajectory::Kind::kLinear;
    seg.spec.position.start = from;
    seg.spec.position.velocity = (to - from) / duration;
    seg.spec.position.duration = duration;
    seg.gains = PressGains(plan);
    const std::string next =
        k + 2 < points.size() ? "spiral_" + std::to_string(k + 1) : std::string("failure");
    seg.guards = {DisplacementGuard(-s.up, kDropDepth, "insert")};
    seg.guards.push_back(next == "failure"
                             ? TimeoutGuard(duration, next, control::FailureReason::kMissed)
                             : TimeoutGuard(duration, next));
    spiral.push_back(std::move(seg));
  }
  plan.phases = {Approach(s, "descend"), descend};
  for (control::Phase& p : spiral) plan.phases.push_back(std::move(p));
  plan.phases.push_back(CompliantInsertPhase(s, plan, plan.success.depth, kInsertTimeout));
  // The search must fit the plan's time limit with the approach and the insertion.
  const double needed = total_time + kApproachTime + kDescendTimeout + kInsertTimeout;
  if (needed > plan.limits.time) plan.limits.time = needed;

  Certificate cert;
  cert.kind = "coverage";
  cert.quantity = "how far the spiral reaches beyond the position uncertainty";
  cert.unit = "m";
  cert.margin = extent - a.position_uncertainty;
  cert.guaranteed = false;  // a search finds the hole if it drops in; nothing is promised
  cert.choice = {{"pitch_m", pitch},
                 {"extent_m", extent},
                 {"segments", double(spiral.size())},
                 {"search_time_s", total_time}};
  cert.nominal_choice = "not applicable";
  cert.assumptions = {"the tip drops in when it passes within the capture radius " +
                      std::to_string(capture * 1e3) + " mm of the axis"};
  std::ostringstream summary;
  summary << "Spiral search: touch down on the nominal axis, then trace "
          << (s.dimension == 3 ? "an Archimedean spiral" : "a widening sweep") << " of pitch "
          << pitch * 1e6 << " um out to " << extent * 1e3 << " mm under a " << kPress << " N push ("
          << spiral.size() << " segments, " << total_time
          << " s); when the tip drops in, push it home with zero moment.";
  return Planned(kName, std::move(plan), std::move(cert), summary.str());
}

}  // namespace finemotion::planner::detail
