#include "contact/rotation_zone.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>

#include "geometry/demand.h"

namespace finemotion::contact {

std::vector<geometry::HalfPlane> RotationZoneHalfPlanes(const std::vector<FrictionCone>& cones,
                                                        RotationSense sense) {
  std::vector<geometry::HalfPlane> half_planes;
  for (const FrictionCone& cone : cones) {
    for (const Eigen::Vector3d& e : PlanarConeEdges(cone)) {
      // (P - O) x e > 0  <=>  O_x e_y - O_y e_x < P_x e_y - P_y e_x.
      const Eigen::Vector2d normal(e.y(), -e.x());
      const double offset = cone.apex.x() * e.y() - cone.apex.y() * e.x();
      if (sense == RotationSense::kCcw) {
        half_planes.push_back({normal, offset});
      } else {
        half_planes.push_back({-normal, -offset});
      }
    }
  }
  return half_planes;
}

PlanarRotationZones CalcPlanarRotationZones(const std::vector<ContactPoint>& contacts, double mu,
                                            double theta_u, const geometry::Box2& box) {
  FM_DEMAND(!contacts.empty(), "rotation zones need at least one contact");
  PlanarRotationZones zones;
  zones.box = box;
  for (const ContactPoint& c : contacts) zones.cones.push_back(MakeFrictionCone(c, mu, theta_u));
  for (RotationZone* zone : {&zones.ccw, &zones.cw}) {
    zone->sense = zone == &zones.ccw ? RotationSense::kCcw : RotationSense::kCw;
    zone->half_planes = RotationZoneHalfPlanes(zones.cones, zone->sense);
    zone->polygon = geometry::IntersectHalfPlanes(zone->half_planes, box);
  }
  return zones;
}

namespace {

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The range of c . lambda over {lambda >= 0 : E lambda = b} in two rows: the extremes are at
// vertices (two columns) or, if the set is unbounded, along rays (two antiparallel columns,
// or three columns with a positive combination zero). nullopt when the set is empty.
struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
};

std::optional<Range> LinearRange(const std::vector<Eigen::Vector2d>& E,
                                 const std::vector<double>& c, const Eigen::Vector2d& b) {
  const std::size_t n = E.size();
  // Relative tolerance for "parallel" and "non-negative": the columns are unit vectors.
  constexpr double kTol = 1e-12;
  Range range;
  bool feasible = false;
  const double scale = std::max(1.0, b.norm());
  // b = 0 is balanced by lambda = 0.
  if (b.norm() == 0) {
    feasible = true;
    range.min = range.max = 0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    // One column alone, parallel to b.
    if (std::abs(Cross2(E[i], b)) <= kTol * scale && E[i].dot(b) > 0) {
      const double t = E[i].dot(b) / E[i].squaredNorm();
      feasible = true;
      range.min = std::min(range.min, c[i] * t);
      range.max = std::max(range.max, c[i] * t);
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      const double det = Cross2(E[i], E[j]);
      if (std::abs(det) <= kTol) continue;
      const double li = Cross2(b, E[j]) / det;
      const double lj = Cross2(E[i], b) / det;
      if (li < -kTol * scale || lj < -kTol * scale) continue;
      feasible = true;
      const double value = c[i] * std::max(li, 0.0) + c[j] * std::max(lj, 0.0);
      range.min = std::min(range.min, value);
      range.max = std::max(range.max, value);
    }
  }
  if (!feasible) return std::nullopt;
  // Rays d >= 0 with E d = 0 change c . lambda without bound when c . d != 0.
  const auto ray = [&](double value) {
    if (value < 0) range.min = -std::numeric_limits<double>::infinity();
    if (value > 0) range.max = std::numeric_limits<double>::infinity();
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (std::abs(Cross2(E[i], E[j])) <= kTol && E[i].dot(E[j]) < 0) {
        ray(c[i] * E[j].norm() + c[j] * E[i].norm());
      }
      for (std::size_t k = 0; k < n; ++k) {
        if (k == i || k == j) continue;
        const double det = Cross2(E[i], E[j]);
        if (std::abs(det) <= kTol) continue;
        // alpha E_i + beta E_j = -E_k with alpha, beta > 0.
        const double alpha = Cross2(-E[k], E[j]) / det;
        const double beta = Cross2(E[i], -E[k]) / det;
        if (alpha > kTol && beta > kTol) ray(alpha * c[i] + beta * c[j] + c[k]);
      }
    }
  }
  return range;
}

}  // namespace

ForceBalanceZones CalcForceBalanceZones(const std::vector<FrictionCone>& cones,
                                        const Eigen::Vector2d& applied_force,
                                        const geometry::Box2& box) {
  FM_DEMAND(applied_force.allFinite(), "non-finite applied force");
  ForceBalanceZones zones;
  zones.applied_force = applied_force;
  zones.ccw.sense = RotationSense::kCcw;
  zones.cw.sense = RotationSense::kCw;
  std::vector<Eigen::Vector2d> columns;
  std::vector<double> moments;  // P x e for each cone edge e at P
  for (const FrictionCone& cone : cones) {
    for (const Eigen::Vector3d& e : PlanarConeEdges(cone)) {
      columns.push_back(e.head<2>());
      moments.push_back(Cross2(cone.apex.head<2>(), e.head<2>()));
    }
  }
  const std::optional<Range> range = LinearRange(columns, moments, -applied_force);
  if (!range) return zones;
  zones.status = BalanceStatus::kBalanced;
  const Eigen::Vector2d& F = applied_force;
  // O x F = O_x F_y - O_y F_x: ccw needs O x F > -min, i.e. (-F_y, F_x) . O < min.
  if (std::isfinite(range->min)) {
    zones.ccw.half_planes.push_back({Eigen::Vector2d(-F.y(), F.x()), range->min});
  }
  if (std::isfinite(range->max)) {
    zones.cw.half_planes.push_back({Eigen::Vector2d(F.y(), -F.x()), -range->max});
  }
  for (RotationZone* zone : {&zones.ccw, &zones.cw}) {
    if (zone->half_planes.empty() || F.norm() == 0) {
      // Unbounded moment (a squeeze the cones admit), or no applied force to turn the
      // moment with O: no point guarantees the sense... unless the range itself does.
      const bool everywhere =
          F.norm() == 0 && !zone->half_planes.empty() &&
          (zone->sense == RotationSense::kCcw ? range->min > 0 : range->max < 0);
      zone->half_planes.clear();
      zone->polygon =
          everywhere ? geometry::IntersectHalfPlanes({}, box) : geometry::ConvexPolygon{};
      continue;
    }
    zone->polygon = geometry::IntersectHalfPlanes(zone->half_planes, box);
  }
  return zones;
}

SpatialRotationZones CalcSpatialRotationZones(const std::vector<ContactPoint>& contacts, double mu,
                                              double theta_u, const Eigen::Vector3d& axis,
                                              const geometry::Box3& box, int cone_edges,
                                              ConeFit fit) {
  FM_DEMAND(!contacts.empty(), "rotation zones need at least one contact");
  FM_DEMAND(axis.allFinite() && axis.norm() > 0, "the moment axis must be finite and non-zero");
  SpatialRotationZones zones;
  zones.box = box;
  zones.axis = axis.normalized();
  zones.cone_edges = cone_edges;
  zones.fit = fit;
  zones.positive.sign = 1;
  zones.negative.sign = -1;
  for (const ContactPoint& c : contacts) {
    const FrictionCone cone = MakeFrictionCone(c, mu, theta_u);
    zones.cones.push_back(cone);
    for (const Eigen::Vector3d& g : PolyhedralConeEdges(cone, cone_edges, fit)) {
      // (g x a) . (O - P) < 0  <=>  (g x a) . O < (g x a) . P. A zero normal (g parallel to
      // a) gives 0 < 0: no point, as it should (that edge has no moment about a).
      const Eigen::Vector3d normal = g.cross(zones.axis);
      const double offset = normal.dot(cone.apex);
      zones.positive.half_spaces.push_back({normal, offset});
      zones.negative.half_spaces.push_back({-normal, -offset});
    }
  }
  for (SpatialRotationZone* zone : {&zones.positive, &zones.negative}) {
    zone->polyhedron = geometry::IntersectHalfSpaces(zone->half_spaces, box);
  }
  return zones;
}

bool InSpatialZoneCircular(const std::vector<FrictionCone>& cones, const Eigen::Vector3d& axis,
                           const Eigen::Vector3d& p_HO, int sign) {
  const Eigen::Vector3d a = axis.normalized() * sign;
  for (const FrictionCone& cone : cones) {
    // The moment of f about a is -f . v with v = a x (O - P): positive for every f in the
    // cone iff the cone lies strictly beyond 90 deg from v.
    const Eigen::Vector3d v = a.cross(p_HO - cone.apex);
    if (!(cone.axis.dot(v) + v.norm() * std::sin(cone.half_angle) < 0)) return false;
  }
  return true;
}

double SpatialMoment(const std::vector<Eigen::Vector3d>& points,
                     const std::vector<Eigen::Vector3d>& forces, const Eigen::Vector3d& p_HO,
                     const Eigen::Vector3d& axis) {
  FM_DEMAND(points.size() == forces.size(), "one force per point");
  double moment = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    moment += (points[i] - p_HO).cross(forces[i]).dot(axis.normalized());
  }
  return moment;
}

double PlanarMoment(const std::vector<Eigen::Vector3d>& points,
                    const std::vector<Eigen::Vector3d>& forces, const Eigen::Vector2d& p_HO) {
  FM_DEMAND(points.size() == forces.size(), "one force per point");
  double moment = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d r = points[i].head<2>() - p_HO;
    moment += r.x() * forces[i].y() - r.y() * forces[i].x();
  }
  return moment;
}

}  // namespace finemotion::contact
