// One-point entry (PHYSICS.md §6, reconstructed; the paper's eq. 21 is lost): tilt the peg
// by θ0, lower it with its lowest corner C inside the mouth until its side touches the mouth
// edge K, set O := K and push toward K with a moment that uprights the peg; it pivots about
// K, sliding in, and a compliant insertion finishes. The phases are those of the
// hand-written data/plans/planar_one_point.json, with every number derived from the task.

#include <cmath>
#include <sstream>

#include "planner/entry_analysis.h"
#include "planner/plan_builder.h"
#include "planner/section.h"
#include "planner/strategies.h"
#include "planner/whitney.h"

namespace finemotion::planner::detail {
namespace {

// The pivot stops this short of upright, as a fraction of the wedging onset tilt c/μ
// (PHYSICS.md §8): well inside the range where a compliant push cannot wedge the peg.
constexpr double kResidualOfWedgingTilt = 0.4;
constexpr double kPivotTimeout = 2.0;  // s
constexpr double kWedgedDwell = 0.1;   // s: two-point contact held this long in the pivot
// The insertion's O is optimised over contacts at least this many times the wedging depth.
constexpr double kBeyondWedging = 1.1;

}  // namespace

UprightStage PlanUprightStage(const io::Task& task, const EntryAnalysis& a, const Section& s,
                              const control::Plan& plan, double tilt,
                              const control::ReferencePointRule& pivot_point,
                              const Eigen::Vector2d& contact_normal, const RobustOptions& options) {
  const double r = a.peg_radius, R = a.hole_radius;
  UprightStage stage;
  // Pivot about the contact: O there, so the contact force exerts no moment about O and
  // cannot oppose the turn; pushed onto the contact along its normal, so holding it needs no
  // friction; a moment of push × r turning the peg upright (negative about `turn`).
  control::Phase& pivot = stage.pivot;
  pivot.name = "pivot";
  pivot.spec.reference_point = pivot_point;
  pivot.spec.sigma_f = s.SigmaF(0, 0, 1);
  pivot.spec.sigma_tau = s.SigmaTau(0, 1, 1);
  pivot.orientation_from_current = true;
  pivot.spec.force.start = -kPress * s.Direction(contact_normal);
  pivot.spec.moment.start = -kPress * r * s.turn;
  control::ControllerGains press = PressGains(plan);
  press.moment_ki = 0;
  pivot.gains = press;
  const double mu_high = a.mu_high > 0 ? a.mu_high : a.mu_low;
  const double wedging_tilt =
      mu_high > 0 ? a.clearance_ratio / mu_high : a.whitney.at_check_depth.tilt;
  stage.residual = std::min(kResidualOfWedgingTilt * wedging_tilt, 0.5 * tilt);
  pivot.guards = {
      ContactStateGuard("two_point", kWedgedDwell, "failure", control::FailureReason::kWedged),
      RotationGuard(s.turn, -(tilt - stage.residual), "insert"),
      TimeoutGuard(kPivotTimeout, "failure", control::FailureReason::kTimeout)};

  // Insert: zero moment, push along −up, O where the two-point zone is widest for the
  // contacts the pivot can leave (tilt up to the residual plus θ_u, relative to the true
  // hole; its sign is not known, so O stays on the axis). Contacts shallower than the wedging
  // depth μ D are left out of that worst case: no O turns the peg there
  // (planner/two_point_margin.h), so including them would only drag O toward the bottom
  // (the section does so through tilt_high, a 3D box through the depth of its contacts).
  // When even the rest has no positive margin, O is the bottom centre.
  const double wedging_depth = 2 * mu_high * R;
  stage.tilt_high = stage.residual + a.orientation_uncertainty;
  if (wedging_depth > 0 && wedging_depth < task.success.depth) {
    stage.tilt_high = std::min(
        stage.tilt_high, CalcTwoPointContactAtDepth(r, R, kBeyondWedging * wedging_depth).tilt);
  }
  stage.insert_point =
      ChooseTwoPointPoint(task, stage.tilt_high, stage.residual,
                          /*on_axis=*/true, kBeyondWedging * wedging_depth, options);
  stage.robust_insert = stage.insert_point.robust.margin > 0;
  control::Phase& insert = stage.insert;
  insert.name = "insert";
  if (stage.robust_insert) {
    const Eigen::VectorXd& o = stage.insert_point.robust.design;
    insert.spec.reference_point.p_LO0 = s.PegPoint(Eigen::Vector2d(o(0), o(1)));
  }
  insert.spec.sigma_f = s.SigmaF(0, 0, s.dimension == 2 ? 1 : 0);
  insert.spec.sigma_tau = s.SigmaTau(0, 0, 1);
  insert.position_relative = true;
  insert.orientation_from_current = true;
  insert.spec.force.start = -kInsertPush * s.up;
  insert.gains = PressGains(plan);
  insert.guards = {DisplacementGuard(-s.up, plan.success.depth, "success"),
                   TimeoutGuard(kInsertTimeout, "failure", control::FailureReason::kJammed)};
  return stage;
}

void RecordUprightStage(const UprightStage& stage, Certificate& cert) {
  if (stage.robust_insert) {
    const RobustResult& robust = stage.insert_point.robust;
    cert.choice.emplace_back("insert_p_LO_across_m", robust.design(0));
    cert.choice.emplace_back("insert_p_LO_axis_m", robust.design(1));
    std::ostringstream note;
    note << "the insertion's O keeps a two-point margin of at least " << robust.margin * 1e3
         << " mm for contacts with tilt up to " << stage.tilt_high << " rad (deeper than "
         << kBeyondWedging << " mu D); shallower two-point contacts can wedge for any O";
    cert.assumptions.push_back(note.str());
  } else {
    cert.assumptions.push_back(
        "the insertion's O is the bottom centre: no O has a positive two-point margin for the "
        "contacts the pivot can leave");
  }
}

PlanResult PlanOnePoint(const io::Task& task, const PlanOptions& options) {
  constexpr std::string_view kName = "one_point";
  if (task.kind != io::TaskKind::kPegInHole) {
    return NotPlanned(PlanStatus::kInvalidTask, kName, "one_point needs a peg_in_hole task");
  }
  const EntryAnalysis a = AnalyzeEntry(task);
  const double r = a.peg_radius, R = a.hole_radius;
  const double theta0 = a.one_point.tilt;
  const double delta = a.position_uncertainty;
  if (!(theta0 > 0)) {
    return NotPlanned(PlanStatus::kInfeasible, kName,
                      "the orientation uncertainty is at least the friction angle: no tilt "
                      "is sure to stick at the mouth edge (PHYSICS.md section 6)");
  }
  const double margin = a.one_point.delta_max - delta;
  if (!(margin > 0)) {
    std::ostringstream why;
    why << "the position uncertainty " << delta * 1e3 << " mm exceeds the one-point entry zone "
        << a.one_point.delta_max * 1e3 << " mm";
    return NotPlanned(PlanStatus::kInfeasible, kName, why.str());
  }
  const Section s = SectionOf(task);
  control::Plan plan = StartPlan(task, kName);
  const double c = std::cos(theta0), sn = std::sin(theta0);

  // Approach: the lowest corner C = B − r (cos θ0, sin θ0) over the middle of the window,
  // which starts at K (a = −R), kApproachClearance above the mouth.
  const Eigen::Vector2d corner(-R + 0.5 * a.one_point.window, kApproachClearance);
  const Eigen::Vector2d bottom = corner + r * Eigen::Vector2d(c, sn);
  const control::Phase approach = ApproachPhase(s, bottom, theta0, "descend");

  // Descend: force-controlled along −up, held stiffly elsewhere, until C lands (missed: on
  // the top surface) or the side meets K (the force turns toward −across).
  control::Phase descend = PressPhase("descend", s.SigmaF(1, 0, 1), -kPress * s.up, plan);
  descend.gains = StiffPressGains(plan);
  descend.guards = {
      ForceGuard(-s.up, kTouch, kTouchDwell, "failure", control::FailureReason::kMissed),
      ForceGuard(-s.across, 0.4 * kTouch, kTouchDwell, "pivot"),
      TimeoutGuard(kDescendTimeout, "failure", control::FailureReason::kMissed)};

  // Pivot about K: O := K fixed in W, pushed toward K along the side's normal (c, sn); then
  // the insertion with the robust on-axis O.
  const Eigen::Vector3d K = s.Point(-R, 0);
  control::ReferencePointRule at_K;
  at_K.kind = control::ReferencePointRule::Kind::kWorldFixed;
  at_K.p_WO0 = K;
  UprightStage upright =
      PlanUprightStage(task, a, s, plan, theta0, at_K, Eigen::Vector2d(c, sn), options.robust);
  upright.pivot.spec.position.start = K;
  plan.phases = {approach, descend, upright.pivot, upright.insert};
  const double residual = upright.residual;

  Certificate cert;
  cert.kind = "zone_distance";
  cert.quantity = "distance from the position uncertainty to the edge of the one-point entry zone";
  cert.unit = "m";
  cert.margin = margin;
  cert.guaranteed = true;
  cert.worst_case = {{"position_offset_m", delta},
                     {"orientation_offset_rad", a.orientation_uncertainty},
                     {"mu", a.mu_low}};
  cert.choice = {{"tilt_rad", theta0},
                 {"window_m", a.one_point.window},
                 {"delta_max_m", a.one_point.delta_max}};
  cert.uncertainty = {
      {"position_offset_m", {-delta, delta}},
      {"orientation_offset_rad", {-a.orientation_uncertainty, a.orientation_uncertainty}},
      {"mu", {a.mu_low, a.mu_high}}};
  cert.nominal_choice =
      "tilt = friction angle (no allowance for the orientation uncertainty): sticking at K is "
      "then not guaranteed, leaving only the direct window";
  cert.nominal_margin = a.orientation_uncertainty > 0 ? a.direct_window - delta : margin;
  cert.assumptions = {
      "the one-point window is a reconstruction (PHYSICS.md section 6): checked by simulation",
      "sticking at K uses the lowest friction of the range; tilt evaluated at phi - 2 theta_u"};
  RecordUprightStage(upright, cert);
  if (s.dimension == 3) {
    cert.assumptions.push_back(
        "3D: the analysis is exact in the plane of tilt (x-z); offsets across it are "
        "approximate and must be checked by simulation");
  }
  PlanResult result;
  result.status = PlanStatus::kPlanned;
  result.strategy = std::string(kName);
  result.certificate = cert;
  std::ostringstream summary;
  summary << "One-point entry: tilt the peg by " << theta0 * 180 / M_PI
          << " deg, land its lowest corner in the " << a.one_point.window * 1e3
          << " mm window at the mouth edge K, pivot about K with O = K until it is within "
          << residual * 180 / M_PI << " deg of upright, then push it in with zero moment about "
          << (upright.robust_insert ? "a robust O on its axis" : "its bottom centre")
          << ". The position uncertainty of " << delta * 1e3
          << " mm is inside the one-point entry zone of " << a.one_point.delta_max * 1e3
          << " mm by " << margin * 1e3 << " mm.";
  result.summary = summary.str();
  result.plan = std::move(plan);
  return result;
}

}  // namespace finemotion::planner::detail
