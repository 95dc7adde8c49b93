// Two-point contact (paper §4.2, Fig. 4; PHYSICS.md §6): enter upright; once the peg is in
// the bore, keep zero moment about a reference point O and push down with zero lateral
// force. In two-point contact every reaction in the friction cones turns the peg upright
// about O iff O lies in the zone Z_cw, whatever the push (planner/two_point_margin.h). O is
// fixed on the peg's axis (off it, a one-point contact before the two-point one could turn
// the peg the wrong way, and the tilt's side is unknown) and chosen by the robust max–min
// of planner/robust_max_min.h to keep the widest margin over the two-point contacts the
// uncertainty can produce: tilt up to θ_u (the shallowest contact, where the zone is
// narrowest), friction over its range, the cone at the mouth edge widened by up to θ_u. The
// margin is that of the plane of tilt (in 3D the diametral section, where the planar
// analysis is exact for a cylinder's moments about the tilt axis).

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <sstream>

#include "planner/entry_analysis.h"
#include "planner/plan_builder.h"
#include "planner/section.h"
#include "planner/spatial_two_point.h"
#include "planner/strategies.h"
#include "planner/two_point_margin.h"
#include "planner/whitney.h"

namespace finemotion::planner::detail {
namespace {

constexpr double kEntryDepth = 0.002;   // m below the mouth where the two-point phase begins
constexpr double kTwoPointTimeout = 4;  // s

// The azimuths of a box peg's tilt: the square's
// symmetry maps every tilt direction into [0, π/4] (a reflection turns the yaw's sign, which
// its range covers).
constexpr double kSquareSymmetry = std::numbers::pi / 4;

// The box's jam poses, remembered by their uncertainty (tilt, azimuth, yaw, slack): the outer
// solve of the max–min evaluates the same few worst cases at thousands of designs, and the
// pose, which depends on u alone, costs more than the margin on it. Direct-mapped by a hash
// of the values' bits; a pose is a pure function of them, so a hit is the same bytes as a
// recomputation and the plan does not depend on the cache.
class BoxPoseCache {
 public:
  BoxPoseCache(double a, double R) : a_(a), R_(R), slots_(kSlots) {}
  const SpatialTwoPointPose& Get(const Eigen::VectorXd& u) {
    const std::array<double, 4> key = {u(0), u(1), u(4), u(5)};
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (double k : key) {
      h ^= std::bit_cast<std::uint64_t>(k) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    Slot& slot = slots_[h % kSlots];
    if (!slot.used || slot.key != key) {
      slot.pose = CalcBoxTwoPointPose(a_, R_, key[0], key[1], key[2], key[3]);
      slot.key = key;
      slot.used = true;
    }
    return slot.pose;
  }

 private:
  static constexpr std::size_t kSlots = 509;  // a prime: spreads the hashes; ~0.5 MB
  struct Slot {
    bool used = false;
    std::array<double, 4> key{};
    SpatialTwoPointPose pose;
  };
  double a_, R_;
  std::vector<Slot> slots_;
};

struct TwoPointProblem {
  SearchBox design;       // O = (across, along the axis) in the peg frame, m
  SearchBox uncertainty;  // see TwoPointChoice
  std::vector<std::string> names;
  Eigen::VectorXd nominal_u;
  MarginFunction margin;
  std::function<double(const Eigen::VectorXd&)> depth;
  bool spatial = false;
};

// The plane of tilt (planner/two_point_margin.h): a planar peg, or the diametral section of
// a 3D peg.
TwoPointProblem MakeSectionProblem(const io::Task& task, double tilt_high, double nominal_tilt,
                                   bool on_axis) {
  const EntryAnalysis a = AnalyzeEntry(task);
  TwoPointProblem p;
  const double r = a.peg_radius, R = a.hole_radius, theta_u = a.orientation_uncertainty;
  // The deepest two-point contact that matters is at the success depth, below which the
  // phase has ended; the shallowest comes with the largest tilt.
  const double tilt_low =
      std::min(CalcTwoPointContactAtDepth(r, R, task.success.depth).tilt, tilt_high);
  p.uncertainty.lower = Eigen::Vector3d(tilt_low, a.mu_low, 0);
  p.uncertainty.upper = Eigen::Vector3d(tilt_high, a.mu_high, theta_u);
  p.names = {"tilt_rad", "mu", "cone_widening_rad"};
  p.nominal_u = Eigen::Vector3d(std::clamp(nominal_tilt, tilt_low, tilt_high),
                                0.5 * (a.mu_low + a.mu_high), 0);
  const double across = on_axis ? 0.0 : r;
  p.design.lower = Eigen::Vector2d(across > 0 ? -across : 0.0, 0);  // never −0
  p.design.upper = Eigen::Vector2d(across, task.peg.length);
  p.margin = [r, R](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    const PlanarTwoPointPose pose = CalcPlanarTwoPointPoseAtTilt(r, R, u(0));
    return PlanarTwoPointMargin(pose, u(1), u(2), Eigen::Vector2d(x(0), x(1)));
  };
  p.depth = [r, R](const Eigen::VectorXd& u) {
    return CalcPlanarTwoPointPoseAtTilt(r, R, u(0)).depth;
  };
  return p;
}

// The 3D contacts of a box in a square hole (planner/spatial_two_point.h): any tilt
// direction, the yaw the uncertainty allows, the free lateral slack; O on the axis (the
// tilt's side is unknown).
TwoPointProblem MakeBoxProblem(const io::Task& task, double tilt_high, double min_depth) {
  const EntryAnalysis a = AnalyzeEntry(task);
  TwoPointProblem p;
  p.spatial = true;
  const double r = a.peg_radius, R = a.hole_radius, theta_u = a.orientation_uncertainty;
  // Contacts deeper than the success depth never happen (the phase has ended), unless even
  // the shallowest jam is deeper: then that one is the case to certify. The yaw narrows the
  // bore, so the tilts that jam by then reach below the section's.
  const double shallowest = CalcBoxTwoPointPose(r, R, tilt_high, 0, theta_u, 0.5).depth;
  const double cutoff = std::max(task.success.depth, shallowest);
  const double tilt_min = std::min(CalcBoxTiltAtJamDepth(r, R, cutoff, theta_u), tilt_high);
  p.uncertainty.lower.resize(6);
  p.uncertainty.upper.resize(6);
  p.uncertainty.lower << tilt_min, 0, a.mu_low, 0, -theta_u, 0;
  p.uncertainty.upper << tilt_high, kSquareSymmetry, a.mu_high, theta_u, theta_u, 1;
  p.names = {"tilt_rad", "azimuth_rad", "mu", "cone_widening_rad", "yaw_rad", "slack"};
  p.design.lower = Eigen::Vector2d(0, 0);
  p.design.upper = Eigen::Vector2d(0, task.peg.length);
  // A contact below the cut-off, or above min_depth, counts as none: a lever longer than the
  // peg, more than any real contact's margin.
  const double no_contact = task.peg.length;
  auto cache = std::make_shared<BoxPoseCache>(r, R);
  p.margin = [cache, cutoff, min_depth, no_contact](const Eigen::VectorXd& x,
                                                    const Eigen::VectorXd& u) {
    const SpatialTwoPointPose& pose = cache->Get(u);
    if (pose.depth > cutoff || pose.depth < min_depth) return no_contact;
    return SpatialTwoPointMargin(pose, u(2), u(3), Eigen::Vector3d(x(0), 0, x(1)));
  };
  p.depth = [r, R](const Eigen::VectorXd& u) {
    return CalcBoxTwoPointPose(r, R, u(0), u(1), u(4), u(5)).depth;
  };
  return p;
}

}  // namespace

TwoPointChoice ChooseTwoPointPoint(const io::Task& task, double tilt_high, double nominal_tilt,
                                   bool on_axis, double min_depth, const RobustOptions& options) {
  const bool box = task.dimension == 3 && task.peg.shape == geometry::PegShape::kBox;
  const TwoPointProblem section = MakeSectionProblem(task, tilt_high, nominal_tilt, on_axis);
  const TwoPointProblem problem = box ? MakeBoxProblem(task, tilt_high, min_depth) : section;
  TwoPointChoice choice;
  choice.uncertainty = problem.uncertainty;
  choice.uncertainty_names = problem.names;
  choice.nominal_u = section.nominal_u;
  choice.contact_depth = problem.depth;
  choice.spatial = problem.spatial;
  // The nominal choice: the best O for the nominal contact alone (no uncertainty), in the
  // plane of tilt, as an analysis without the 3D contacts would make it; its worst case is
  // taken over the full (for the box, 3D) uncertainty.
  const SearchBox nominal_box{section.nominal_u, section.nominal_u};
  const RobustResult nominal = SolveRobustMaxMin(section.margin, section.design, nominal_box,
                                                 section.design.Centre(), options);
  choice.nominal_design = nominal.design;
  const WorstCase nominal_worst =
      FindWorstCase(problem.margin, nominal.design, problem.uncertainty, options);
  const WorstCase nominal_dense =
      DenseRecheck(problem.margin, nominal.design, problem.uncertainty, options.recheck_samples);
  choice.nominal_margin = std::min(nominal_worst.value, nominal_dense.value);
  // The robust choice, started from the nominal one.
  choice.robust = SolveRobustMaxMin(problem.margin, problem.design, problem.uncertainty,
                                    nominal.design, options);
  return choice;
}

PlanResult PlanTwoPoint(const io::Task& task, const PlanOptions& options) {
  constexpr std::string_view kName = "two_point";
  if (task.kind != io::TaskKind::kPegInHole) {
    return NotPlanned(PlanStatus::kInvalidTask, kName, "two_point needs a peg_in_hole task");
  }
  const EntryAnalysis a = AnalyzeEntry(task);
  const Section s = SectionOf(task);
  const double R = a.hole_radius, theta_u = a.orientation_uncertainty;
  // The peg enters upright: with O on its axis the side the contact takes does not matter,
  // and the worst-case margin only falls as the largest tilt grows, so no commanded tilt is
  // the best one; the largest tilt is then θ_u.
  const double success_depth = task.success.depth;
  if (theta_u <= 0) {
    // No tilt at all: the peg cannot meet two-point contact; a direct insertion is the plan.
    return NotPlanned(PlanStatus::kInfeasible, kName,
                      "with no orientation uncertainty and no tilt there is no two-point "
                      "contact to plan for: use direct");
  }
  const TwoPointChoice chosen =
      ChooseTwoPointPoint(task, theta_u, 0.0, /*on_axis=*/true, /*min_depth=*/0, options.robust);
  const RobustResult& robust = chosen.robust;
  const double nominal_margin = chosen.nominal_margin;
  const SearchBox& box = chosen.uncertainty;

  Certificate cert;
  cert.kind = "moment_margin";
  cert.quantity =
      "clockwise (uprighting) moment about O per newton of contact reaction, the least over "
      "every edge of both friction cones: the distance from O into the zone Z_cw";
  cert.unit = "m";
  cert.margin = robust.margin;
  cert.guaranteed = robust.margin > 0;
  const double worst_depth = chosen.contact_depth(robust.worst_case.u);
  cert.worst_case.clear();
  cert.uncertainty.clear();
  for (int i = 0; i < box.size(); ++i) {
    const std::string& name = chosen.uncertainty_names[i];
    cert.worst_case.emplace_back(name, robust.worst_case.u(i));
    cert.uncertainty.push_back({name, {box.lower(i), box.upper(i)}});
    if (i == 0) cert.worst_case.emplace_back("contact_depth_m", worst_depth);
  }
  cert.choice = {{"p_LO_across_m", robust.design(0)}, {"p_LO_axis_m", robust.design(1)}};
  std::ostringstream nominal_text;
  nominal_text << "O at the centre of the zone for the nominal contact alone (tilt "
               << chosen.nominal_u(0) << " rad, mu " << chosen.nominal_u(1)
               << (chosen.spatial ? ", in the plane of tilt of a side" : "")
               << ", no widening): p_LO = (" << chosen.nominal_design(0) << ", "
               << chosen.nominal_design(1) << ") m";
  cert.nominal_choice = nominal_text.str();
  cert.nominal_margin = nominal_margin;
  RecordSearch(robust, cert);
  cert.assumptions = {
      "quasi-static two-point contact with Coulomb cones; the reaction may be any force in "
      "the cones, so the guarantee holds for any push",
      "the mouth edge's cone is widened by the orientation uncertainty, the wall's is not",
      "a dense re-check and a global search, not a proof: see docs/planning.md"};
  if (chosen.spatial) {
    cert.assumptions.push_back(
        "3D box: the contacts of the first jam for every tilt direction, yaw about the axis "
        "within the orientation uncertainty and lateral slack (corner on a wall, vertical "
        "edge on a mouth edge, both walls along a diagonal), with circular friction cones "
        "(planner/spatial_two_point.h); a positive margin puts O inside the certified volume");
  } else if (s.dimension == 3) {
    cert.assumptions.push_back(
        "3D: the margin is that of the diametral section in the plane of tilt (exact for a "
        "cylinder, whose contacts stay in that plane), with O on the axis so that any tilt "
        "direction is covered");
  }
  if (!cert.guaranteed) {
    std::ostringstream why;
    why << "no reference point keeps the two-point zone for every contact: the best worst-case "
           "margin is "
        << robust.margin * 1e3 << " mm, at a contact " << worst_depth * 1e3 << " mm deep (tilt "
        << robust.worst_case.u(0) << " rad), where mu D = " << a.mu_high * 2 * R * 1e3
        << " mm allows wedging";
    PlanResult result = NotPlanned(PlanStatus::kInfeasible, kName, why.str());
    result.certificate = cert;
    return result;
  }

  control::Plan plan = StartPlan(task, kName);
  // The bottom kApproachClearance above the mouth, on the nominal axis.
  const control::Phase approach =
      ApproachPhase(s, Eigen::Vector2d(0, kApproachClearance), 0, "descend");

  // Descend: pushed along −up, free (zero force) across so that a chamfer or the mouth can
  // centre it, upright; on into the bore.
  control::Phase descend =
      PressPhase("descend", s.SigmaF(0, 0, s.dimension == 2 ? 1 : 0), -kPress * s.up, plan);
  descend.guards = {DisplacementGuard(-s.up, kApproachClearance + kEntryDepth, "two_point"),
                    TimeoutGuard(kDescendTimeout, "failure", control::FailureReason::kMissed)};

  // Two-point: zero moment about the robust O, zero lateral force, push along −up.
  control::Phase two_point;
  two_point.name = "two_point";
  two_point.spec.reference_point.kind = control::ReferencePointRule::Kind::kObjectFixed;
  two_point.spec.reference_point.p_LO0 =
      s.PegPoint(Eigen::Vector2d(robust.design(0), robust.design(1)));
  two_point.spec.sigma_f = s.SigmaF(0, 0, s.dimension == 2 ? 1 : 0);
  two_point.spec.sigma_tau = s.SigmaTau(0, 0, 1);
  two_point.orientation_from_current = true;
  two_point.spec.force.start = -kInsertPush * s.up;
  control::ControllerGains press = PressGains(plan);
  press.moment_ki = 0;
  two_point.gains = press;
  two_point.guards = {
      DisplacementGuard(-s.up, std::max(success_depth - kEntryDepth, 0.0) + 1e-4, "success"),
      TimeoutGuard(kTwoPointTimeout, "failure", control::FailureReason::kWedged)};
  two_point.certificate = CertificateJson(cert);
  plan.phases = {approach, descend, two_point};

  PlanResult result;
  result.status = PlanStatus::kPlanned;
  result.strategy = std::string(kName);
  result.certificate = cert;
  std::ostringstream summary;
  summary << "Two-point contact: enter upright, then push down with zero lateral force and zero "
             "moment about O = ("
          << robust.design(0) * 1e3 << ", " << robust.design(1) * 1e3
          << ") mm in the peg frame. Every two-point contact the uncertainty allows (tilt up to "
          << box.upper(0) << " rad, contacts from " << worst_depth * 1e3
          << " mm deep) turns the peg upright about O with a margin of at least "
          << robust.margin * 1e3 << " mm of lever per newton of reaction; the nominal choice of O "
          << "would keep " << nominal_margin * 1e3 << " mm.";
  result.summary = summary.str();
  result.plan = std::move(plan);
  return result;
}

}  // namespace finemotion::planner::detail
