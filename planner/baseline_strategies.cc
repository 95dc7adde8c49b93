// Baselines (never chosen by auto): what users compare a planned strategy with. None comes
// with a guarantee; their certificates say what they cover (kind "coverage") or "none".

#include <algorithm>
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
// The tilted-peg search. The slide starts and ends this far beyond the band of position
// uncertainty: the corner must land on the top surface, not in the mouth, whatever the offset
// and the approach's tracking error, and the slide must still cross the far end of the band
// with the corner lagging behind its set-point under friction.
constexpr double kSlideMargin = 0.0002;  // m
// m/s: slow enough that a corner crossing a sharp mouth edge rides down it on its side (the
// geometry lets it sink at v / tan θ, below the ~6 mm/s at which the push drives it down
// through free space, for any tilt above 5°), so the drop ends with the side on the edge.
constexpr double kSlideSpeed = 0.0005;
constexpr double kSlideSettle = 0.2;  // s after the slide's set-point stops: the lag catches up
// The slide's hold, as a damping of this many per control period (k_v = 0.4 × rate: 400/s at
// 1 kHz, the most the force-controlled directions are damped with), critically damped
// (k_p = k_v² / 4). Stiffer than StiffPressGains: the corner lags behind its set-point by
// the sliding friction times the compliance at the corner, and it springs forward by as much
// when the friction vanishes at the mouth edge, which must stay well inside the window.
constexpr double kSlideDampingPerPeriod = 0.4;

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

// The longest the plan can run: each phase until its latest timeout guard.
double LongestRun(const control::Plan& plan) {
  double total = 0;
  for (const control::Phase& phase : plan.phases) {
    double longest = 0;
    for (const control::Guard& g : phase.guards) {
      if (g.kind == control::Guard::Kind::kTimeout) longest = std::max(longest, g.after);
    }
    total += longest;
  }
  return total;
}

// How far a position-controlled hold of stiffness kp (1/s²) at the lowest corner C of a peg
// tilted by `tilt` lets C lag behind its set-point while it slides under kPress: the closed
// loop leaves a static error kp⁻¹ Λ⁻¹ f for a disturbance f at C, and for a force across at
// C the inverse inertia there is 1/m + ρ²/I_c, with ρ the height of the centre of mass above
// C and I_c the inertia about the turn axis. The peg is uniform, as the simulator models it;
// an arm's larger inertia only lessens the lag.
double SlideLag(const io::Task& task, const EntryAnalysis& a, double tilt, double kp) {
  const double m = task.peg.mass, r = a.peg_radius, L = task.peg.length;
  const double width_term = task.peg.shape == geometry::PegShape::kCylinder ? 3 * r * r : 4 * r * r;
  const double inertia = m * (width_term + L * L) / 12;
  const double rho = 0.5 * L * std::cos(tilt) + r * std::sin(tilt);
  const double friction = std::max(a.mu_high, a.mu_low) * kPress;
  return friction * (1 / m + rho * rho / inertia) / kp;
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
  // A passive compliance (an RCC) is a spring: no integral action to wind up against a jam.
  soft.ki_position = soft.ki_orientation = 0;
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

PlanResult PlanTiltedPeg(const io::Task& task, const PlanOptions& options) {
  constexpr std::string_view kName = "tilted_peg";
  if (task.kind != io::TaskKind::kPegInHole) {
    return NotPlanned(PlanStatus::kInvalidTask, kName, "tilted_peg needs a peg_in_hole task");
  }
  const EntryAnalysis a = AnalyzeEntry(task);
  const Section s = SectionOf(task);
  const double r = a.peg_radius, delta = a.position_uncertainty;
  // The one-point tilt φ − θ_u: once the corner has dropped past the mouth edge K, the peg is
  // in the configuration the one-point pivot starts from (PHYSICS.md section 6), and any
  // tilt above θ_u keeps the corner, not the bottom face, lowest whatever the hole's tilt.
  const double tilt = a.one_point.tilt;
  if (!(tilt > a.orientation_uncertainty)) {
    std::ostringstream why;
    why << "the one-point tilt " << tilt << " rad (friction angle minus the orientation "
        << "uncertainty) is not above the orientation uncertainty " << a.orientation_uncertainty
        << " rad: the corner is not sure to be the lowest point, nor to stick at the mouth edge";
    return NotPlanned(PlanStatus::kInfeasible, kName, why.str());
  }
  control::Plan plan = StartPlan(task, kName);
  control::ControllerGains slide_gains = StiffPressGains(plan);
  slide_gains.kv_position = slide_gains.kv_orientation =
      kSlideDampingPerPeriod * plan.controller.rate_hz;
  slide_gains.kp_position = slide_gains.kp_orientation =
      0.25 * slide_gains.kv_position * slide_gains.kv_position;
  const double lag = SlideLag(task, a, tilt, slide_gains.kp_position);
  const bool chamfered = a.chamfer.has_value() && a.chamfer->width > 0;
  const double mouth = a.hole_radius + (chamfered ? a.chamfer->width : 0.0);  // m, at the top
  // Where the drop is sensed, past the mouth's edge, and the pivot's contact: with a sharp
  // edge the side rides on K while the corner sinks (depth = travel / tan θ); with a chamfer
  // the corner slides down the face (depth = travel tan α) and the side stays clear of it.
  double travel = 0;
  Eigen::Vector2d contact_normal;  // onto the peg, section coordinates
  control::ReferencePointRule contact;
  contact.kind = control::ReferencePointRule::Kind::kObjectFixed;
  std::ostringstream entry_note;
  if (chamfered) {
    const double alpha = a.chamfer->angle;
    travel = kDropDepth / std::tan(alpha) + lag;
    std::ostringstream why;
    if (!(travel < a.chamfer->width)) {
      why << "the corner must slide " << travel * 1e3 << " mm down the chamfer face before it "
          << "has dropped " << kDropDepth * 1e3 << " mm, more than the chamfer's width "
          << a.chamfer->width * 1e3 << " mm";
    } else if (!(tilt + alpha < std::numbers::pi / 2)) {
      why << "tilted by " << tilt << " rad, the peg's side would rest on the chamfer's top edge "
          << "(the tilt plus the chamfer angle must stay below 90 deg)";
    } else if (!a.chamfer->slides) {
      why << "the chamfer does not let the peg slide down it (tan(alpha) <= mu_high)";
    }
    if (!why.str().empty()) return NotPlanned(PlanStatus::kInfeasible, kName, why.str());
    contact.p_LO0 = s.PegPoint(Eigen::Vector2d(-r, 0));  // the corner, on the face
    contact_normal = Eigen::Vector2d(std::sin(alpha), std::cos(alpha));
    entry_note << "the corner drops onto the chamfer face at most " << travel * 1e3
               << " mm past its top edge, inside its " << a.chamfer->width * 1e3
               << " mm width: the pivot about the corner leaves the peg in the chamfer's capture "
                  "window, and the chamfer guides the insertion (tan(alpha) > mu_high)";
  } else {
    // The corner sinks no faster than the push drives the peg through free space (the
    // damping's terminal speed), so it travels at least kSlideSpeed × that time while it drops.
    const double fall_speed = kPress / (task.peg.mass * slide_gains.kvf_force);  // m/s
    travel = std::max(kDropDepth * std::tan(tilt), kSlideSpeed * kDropDepth / fall_speed) + lag;
    if (!(travel < a.one_point.window)) {
      std::ostringstream why;
      why << "the corner drops in up to " << travel * 1e3 << " mm past the mouth edge (while it "
          << "sinks " << kDropDepth * 1e3 << " mm, plus the hold's lag), beyond the one-point "
          << "window " << a.one_point.window * 1e3 << " mm in which the pivot reaches upright";
      return NotPlanned(PlanStatus::kInfeasible, kName, why.str());
    }
    // The point of the side that is on K when the corner is kDropDepth deep. K's place in W is
    // known only to ±δ, so O cannot be a world_fixed point written into the plan; the pivot
    // turns the peg about K without sliding along it, so this point of the peg stays on K.
    contact.p_LO0 = s.PegPoint(Eigen::Vector2d(-r, kDropDepth / std::cos(tilt)));
    contact_normal = Eigen::Vector2d(std::cos(tilt), std::sin(tilt));
    entry_note << "the corner drops in at most " << travel * 1e3 << " mm past the mouth edge K, "
               << "inside the one-point window " << a.one_point.window * 1e3
               << " mm: the pivot about K uprights the peg without a second contact (PHYSICS.md "
                  "section 6, a reconstruction checked by simulation)";
  }
  // The corner C = B − r (cos θ, sin θ) starts beyond the band on −across, kApproachClearance
  // above the top surface, and slides along +across past the band's far end.
  const double start = -mouth - delta - kSlideMargin;
  const double length = 2 * (delta + kSlideMargin) + travel;
  const double slide_time = length / kSlideSpeed;
  const double c = std::cos(tilt), sn = std::sin(tilt);
  const Eigen::Vector2d corner(start, kApproachClearance);
  const control::Phase approach =
      ApproachPhase(s, corner + r * Eigen::Vector2d(c, sn), tilt, "descend");

  // Touch down, O at the corner: its displacement is the drop the guards measure, and the
  // reaction there exerts no moment about O to disturb the held tilt. Coming down inside the
  // mouth means the hole is further off than the band.
  control::Phase descend = PressPhase("descend", s.SigmaF(1, 0, 1), -kPress * s.up, plan);
  descend.spec.reference_point.p_LO0 = s.PegPoint(Eigen::Vector2d(-r, 0));
  descend.gains = StiffPressGains(plan);
  descend.guards = {ForceGuard(-s.up, 6 * kTouch, 0.02, "slide"),
                    DisplacementGuard(-s.up, kApproachClearance + kDropDepth, "failure",
                                      control::FailureReason::kMissed),
                    TimeoutGuard(kDescendTimeout, "failure", control::FailureReason::kMissed)};

  // Slide: position control along across at kSlideSpeed, the push along −up, tilt held.
  control::Phase slide = descend;
  slide.name = "slide";
  slide.gains = slide_gains;
  slide.spec.position.kind = control::VectorTrajectory::Kind::kLinear;
  slide.spec.position.velocity = kSlideSpeed * s.across;
  slide.spec.position.duration = slide_time;
  slide.guards = {
      DisplacementGuard(-s.up, kDropDepth, "pivot"),
      TimeoutGuard(slide_time + kSlideSettle, "failure", control::FailureReason::kMissed)};

  UprightStage upright =
      PlanUprightStage(task, a, s, plan, tilt, contact, contact_normal, options.robust);
  upright.pivot.position_relative = true;  // out of the section: held where the drop left it
  // Held stiffly out of the section too: with the hole offset across the slide's line the
  // contact's normal leaves the section and pushes the peg out of it. With the plan's own
  // gains (400/s²) the chamfered 3D task's pivot yielded 0.55 mm and 3° of yaw at a 0.5 mm
  // offset in y, and the insertion jammed; held stiffly it succeeded up to the full 0.8 mm.
  control::ControllerGains pivot_gains = StiffPressGains(plan);
  pivot_gains.moment_ki = 0;
  upright.pivot.gains = pivot_gains;
  plan.phases = {approach, descend, slide, upright.pivot, upright.insert};
  plan.limits.time = std::max(plan.limits.time, LongestRun(plan));

  Certificate cert;
  cert.kind = "coverage";
  cert.quantity = "how far the slide reaches beyond the band of position uncertainty at each end";
  cert.unit = "m";
  cert.margin = kSlideMargin;
  cert.guaranteed = false;  // a search finds the hole if the corner drops in; nothing promised
  cert.choice = {{"tilt_rad", tilt},
                 {"slide_start_m", start},
                 {"slide_length_m", length},
                 {"slide_speed_m_per_s", kSlideSpeed},
                 {"search_time_s", slide_time},
                 {"drop_depth_m", kDropDepth},
                 {"drop_travel_m", travel}};
  cert.uncertainty = {{"position_offset_m", {-delta, delta}}};
  cert.nominal_choice = "not applicable";
  std::ostringstream band;
  band << "the corner lands on the top surface and drops in where it crosses the mouth's edge, "
       << "for a true hole offset along x within +-" << (delta + kSlideMargin) * 1e3 << " mm";
  cert.assumptions = {band.str(), entry_note.str()};
  // In 3D the slide is one line, y = 0. A cylinder's lowest point is one point of its rim: it
  // drops in wherever the line crosses the mouth. Tilted about y, a box's lowest feature is
  // the edge of its bottom face, as wide as the peg: it drops in only where all of it is over
  // the mouth.
  const bool edge_leads = s.dimension == 3 && task.peg.shape != geometry::PegShape::kCylinder;
  const double y_reach = edge_leads ? a.radial_clearance : mouth;  // m, |dy| the drop allows
  if (s.dimension == 3) {
    std::ostringstream line;
    line << "3D: one slide along x through the nominal axis (y = 0). "
         << (edge_leads ? "The box's lowest feature is the edge of its bottom face, as wide as "
                          "the peg: it drops in only for |dy| <= "
                        : "The cylinder's lowest point is one point of its rim: it drops in "
                          "wherever the line crosses the mouth, |dy| < ")
         << y_reach * 1e3 << " mm; larger y offsets are not searched. The drop, pivot and "
         << "insertion are analysed in the x-z section: exact for dy = 0, approximate otherwise "
         << "(the contact leaves the section), checked by simulation";
    cert.assumptions.push_back(line.str());
  }
  RecordUprightStage(upright, cert);

  std::ostringstream summary;
  summary << "Tilted-peg search: tilt the peg by " << tilt * 180 / std::numbers::pi
          << " deg (the one-point tilt), touch down with its lowest corner "
          << (delta + kSlideMargin) * 1e3 << " mm before the nominal mouth edge, slide it "
          << length * 1e3 << " mm along +x at " << kSlideSpeed * 1e3 << " mm/s under a " << kPress
          << " N push until it drops " << kDropDepth * 1e3 << " mm into the mouth, pivot about "
          << (chamfered ? "the corner on the chamfer face" : "the mouth edge") << " until within "
          << upright.residual * 180 / std::numbers::pi
          << " deg of upright, then push it in with zero moment about "
          << (upright.robust_insert ? "a robust O on its axis" : "its bottom centre") << ".";
  if (s.dimension == 3) {
    summary << " The slide is one line along x: it covers x offsets within +-"
            << (delta + kSlideMargin) * 1e3 << " mm but y offsets only within "
            << (edge_leads ? "the radial clearance, " : "the mouth's radius, ") << y_reach * 1e3
            << " mm.";
  }
  return Planned(kName, std::move(plan), std::move(cert), summary.str());
}

}  // namespace finemotion::planner::detail
