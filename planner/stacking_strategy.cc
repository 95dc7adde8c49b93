// Stacking (paper §4.1, PHYSICS.md §5): a guarded move down until contact, then a compliant
// move — force control along the plate's nominal normal, zero moment about two axes in the
// contact plane, O at the centroid of the peg's contact face (the first contact point would
// be ideal, but it is unknown). The phases are those of data/plans/stacking.json.
//
// Certificate: with the peg's face tilted by α ≤ θ_u toward any direction d, the first
// contact is the face's rim point P = r d (in the face). The moment about O of a reaction in
// P's friction cone (half-angle atan μ about the plate's normal: the rim is the peg's edge,
// the normal the plate's) must turn the face flush: about the axis t = z × d, negative. The
// margin of O is the least such moment per newton over the cone's edges (circumscribed: the
// guarantee covers the true circular cone), the worst case over d, α and μ; O is chosen by
// the robust max–min over the face.

#include <cmath>
#include <numbers>
#include <sstream>

#include "planner/plan_builder.h"
#include "planner/robust_max_min.h"
#include "planner/strategies.h"

namespace finemotion::planner::detail {
namespace {

constexpr int kConeEdges = 8;
constexpr double kSettleDwell = 0.05;     // s of zero moment: flush
constexpr double kZeroMomentTol = 0.003;  // N m
constexpr double kComplyPush = 3.0;       // N: presses the face flush against friction
constexpr double kComplyTimeout = 3.0;    // s
constexpr double kMomentIntegral = 2;     // 1/s: slow integral on the moment error

double StackingMargin(double r, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const double psi = u(0), alpha = u(1), mu = u(2);
  const Eigen::Vector3d d(std::cos(psi), std::sin(psi), 0);
  const Eigen::Vector3d t = Eigen::Vector3d::UnitZ().cross(d);
  // The face, tilted by α about t (its points toward +d go down), in the plate's frame
  // with the contact point P at the origin.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(alpha, t).toRotationMatrix();
  const Eigen::Vector3d P_face = r * d;
  const Eigen::Vector3d O_face(x(0), x(1), 0);
  const Eigen::Vector3d arm = tilt * (P_face - O_face);  // P − O in the plate's frame
  const double phi = std::atan(mu);
  // Circumscribed polygonal cone: edges at half-angle atan(tan φ / cos(π/k)).
  const double half = std::atan(std::tan(phi) / std::cos(std::numbers::pi / kConeEdges));
  double margin = INFINITY;
  for (int k = 0; k < kConeEdges; ++k) {
    const double beta = 2 * std::numbers::pi * k / kConeEdges;
    const Eigen::Vector3d g(std::sin(half) * std::cos(beta), std::sin(half) * std::sin(beta),
                            std::cos(half));
    margin = std::min(margin, -arm.cross(g).dot(t));
  }
  return margin;
}

}  // namespace

PlanResult PlanStacking(const io::Task& task, const PlanOptions& options) {
  constexpr std::string_view kName = "stacking";
  if (task.kind != io::TaskKind::kStacking) {
    return NotPlanned(PlanStatus::kInvalidTask, kName, "stacking needs a stacking task");
  }
  const double r = task.peg.radius, theta_u = task.uncertainty.orientation;
  const Eigen::Vector3d up = Up(task);
  control::Plan plan = StartPlan(task, kName);

  const Eigen::Vector3d sigma_f =
      task.dimension == 2 ? Eigen::Vector3d(1, 0, 1) : Eigen::Vector3d(1, 1, 0);
  control::Phase descend = PressPhase("descend", sigma_f, -kPress * up, plan);
  descend.guards = {ForceGuard(-up, 6 * kTouch, 0.02, "comply"),
                    TimeoutGuard(5.0, "failure", control::FailureReason::kMissed)};

  control::Phase comply;
  comply.name = "comply";
  comply.spec.reference_point.kind = control::ReferencePointRule::Kind::kObjectFixed;
  comply.spec.sigma_f = descend.spec.sigma_f;
  // Zero moment about the in-plane axes, the rotation about the normal held.
  comply.spec.sigma_tau = task.dimension == 2 ? Eigen::Vector3d(1, 1, 0) : Eigen::Vector3d(0, 0, 1);
  comply.position_relative = true;
  comply.orientation_from_current = true;
  comply.spec.force.start = -kComplyPush * up;
  control::ControllerGains gains = plan.controller.gains;
  gains.moment_ki = kMomentIntegral;
  comply.gains = gains;
  comply.guards = {ZeroMomentGuard(kZeroMomentTol, kSettleDwell, "success")};
  const double slide = plan.success.sliding;
  std::vector<Eigen::Vector3d> lateral = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()};
  if (task.dimension == 3) {
    lateral.push_back(Eigen::Vector3d::UnitY());
    lateral.push_back(-Eigen::Vector3d::UnitY());
  }
  for (const Eigen::Vector3d& axis : lateral) {
    comply.guards.push_back(
        DisplacementGuard(axis, slide, "failure", control::FailureReason::kSlipped));
  }
  comply.guards.push_back(
      TimeoutGuard(kComplyTimeout, "failure", control::FailureReason::kTimeout));

  // The robust O over the face (in 2D the face is the segment [−r, r]: y fixed at 0).
  const double across_y = task.dimension == 3 ? r : 0.0;
  SearchBox design{Eigen::Vector2d(-r, across_y > 0 ? -across_y : 0.0),  // never −0
                   Eigen::Vector2d(r, across_y)};
  const double psi_high = task.dimension == 3 ? 2 * std::numbers::pi : std::numbers::pi;
  SearchBox uncertainty{Eigen::Vector3d(0, 0, task.friction.low),
                        Eigen::Vector3d(psi_high, theta_u, task.friction.high)};
  if (task.dimension == 2) {
    // Two directions only: the rim's two ends, d = ±x.
    uncertainty.lower(0) = 0;
  }
  const MarginFunction f = [r, dim = task.dimension](const Eigen::VectorXd& x,
                                                     const Eigen::VectorXd& u) {
    Eigen::VectorXd v = u;
    if (dim == 2) v(0) = u(0) < 0.5 * std::numbers::pi ? 0 : std::numbers::pi;
    return StackingMargin(r, x, v);
  };
  const RobustResult robust =
      SolveRobustMaxMin(f, design, uncertainty, Eigen::Vector2d::Zero(), options.robust);
  comply.spec.reference_point.p_LO0 = Eigen::Vector3d(robust.design(0), robust.design(1), 0);
  if (task.dimension == 2)
    comply.spec.reference_point.p_LO0 = Eigen::Vector3d(robust.design(0), 0, 0);
  const WorstCase centroid = FindWorstCase(f, Eigen::Vector2d::Zero(), uncertainty, options.robust);
  const WorstCase centroid_dense =
      DenseRecheck(f, Eigen::Vector2d::Zero(), uncertainty, options.robust.recheck_samples);
  plan.phases = {descend, comply};

  Certificate cert;
  cert.kind = "moment_margin";
  cert.quantity =
      "moment about O turning the face flush, per newton of reaction at the first contact "
      "point, the least over the friction cone's edges";
  cert.unit = "m";
  cert.margin = robust.margin;
  cert.guaranteed = robust.margin > 0;
  cert.worst_case = {{"tilt_direction_rad", robust.worst_case.u(0)},
                     {"tilt_rad", robust.worst_case.u(1)},
                     {"mu", robust.worst_case.u(2)}};
  cert.choice = {{"p_LO_x_m", robust.design(0)}, {"p_LO_y_m", robust.design(1)}};
  cert.uncertainty = {{"tilt_direction_rad", {0, psi_high}},
                      {"tilt_rad", {0, theta_u}},
                      {"mu", {task.friction.low, task.friction.high}}};
  cert.nominal_choice = "O at the centroid of the contact face (the paper's choice)";
  cert.nominal_margin = std::min(centroid.value, centroid_dense.value);
  RecordSearch(robust, cert);
  cert.assumptions = {
      "the first contact is the face's rim point lowest under the tilt",
      "quasi-static, with any reaction in the circumscribed friction cone at that point",
      "a dense re-check and a global search, not a proof: see docs/planning.md"};
  comply.certificate = CertificateJson(cert);
  plan.phases[1].certificate = CertificateJson(cert);
  if (!cert.guaranteed) {
    std::ostringstream why;
    why << "no O on the face turns it flush for every first contact: best worst-case margin "
        << robust.margin * 1e3 << " mm";
    PlanResult result = NotPlanned(PlanStatus::kInfeasible, kName, why.str());
    result.certificate = cert;
    return result;
  }

  PlanResult result;
  result.status = PlanStatus::kPlanned;
  result.strategy = std::string(kName);
  result.certificate = cert;
  std::ostringstream summary;
  summary << "Stacking: move down under force control until the face touches, then press with "
          << kComplyPush << " N and keep zero moment about two in-plane axes through O = ("
          << robust.design(0) * 1e3 + 0.0 << ", " << robust.design(1) * 1e3 + 0.0
          << ") mm on the face (its centroid by symmetry), so that the first contact's reaction "
             "turns the face flush. Worst case over a tilt up to "
          << theta_u * 180 / std::numbers::pi << " deg in any direction and mu up to "
          << task.friction.high << ": a lever of " << robust.margin * 1e3
          << " mm per newton of reaction.";
  result.summary = summary.str();
  result.plan = std::move(plan);
  return result;
}

}  // namespace finemotion::planner::detail
