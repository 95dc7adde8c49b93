#include "contact/friction_cone.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

// Two unit vectors completing the axis to a right-handed frame (axis, u, w).
std::pair<Eigen::Vector3d, Eigen::Vector3d> Perpendiculars(const Eigen::Vector3d& axis) {
  // Start from the world axis least aligned with the cone axis: never near-parallel.
  Eigen::Index smallest = 0;
  axis.cwiseAbs().minCoeff(&smallest);
  const Eigen::Vector3d seed = Eigen::Vector3d::Unit(smallest);
  const Eigen::Vector3d u = axis.cross(seed).normalized();
  return {u, axis.cross(u)};
}

}  // namespace

FrictionCone MakeFrictionCone(const ContactPoint& contact, double mu, double theta_u) {
  FM_DEMAND(std::isfinite(mu) && mu >= 0, "friction must be >= 0");
  FM_DEMAND(std::isfinite(theta_u) && theta_u >= 0, "orientation uncertainty must be >= 0");
  FrictionCone cone;
  cone.apex = contact.p_HC;
  cone.axis = contact.nhat_H.normalized();
  cone.half_angle = std::atan(mu) + (contact.normal_on_peg ? theta_u : 0.0);
  FM_DEMAND(cone.half_angle < std::numbers::pi / 2,
            "a friction cone of half-angle >= 90 deg contains every direction");
  return cone;
}

std::vector<Eigen::Vector3d> PlanarConeEdges(const FrictionCone& cone) {
  FM_DEMAND(std::abs(cone.axis.z()) < 1e-12, "a planar cone's axis lies in the x-y plane");
  const Eigen::AngleAxisd plus(cone.half_angle, Eigen::Vector3d::UnitZ());
  const Eigen::AngleAxisd minus(-cone.half_angle, Eigen::Vector3d::UnitZ());
  return {plus * cone.axis, minus * cone.axis};
}

std::vector<Eigen::Vector3d> PolyhedralConeEdges(const FrictionCone& cone, int k, ConeFit fit) {
  FM_DEMAND(k >= 3, "a polyhedral cone needs at least 3 edges");
  // Circumscribed: the k faces touch the circle of radius tan(alpha) at unit height, so the
  // edges reach tan(alpha) / cos(pi / k).
  const double radius = std::tan(cone.half_angle) /
                        (fit == ConeFit::kCircumscribed ? std::cos(std::numbers::pi / k) : 1.0);
  const auto [u, w] = Perpendiculars(cone.axis);
  std::vector<Eigen::Vector3d> edges;
  edges.reserve(k);
  for (int i = 0; i < k; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / k;
    edges.push_back(
        (cone.axis + radius * (std::cos(angle) * u + std::sin(angle) * w)).normalized());
  }
  return edges;
}

bool InCircularCone(const FrictionCone& cone, const Eigen::Vector3d& f, double rel_tol) {
  const double normal = f.dot(cone.axis);
  const double tangential = (f - normal * cone.axis).norm();
  return tangential <= std::tan(cone.half_angle) * normal + rel_tol * f.norm();
}

std::vector<Wrench> WrenchConeGenerators(const FrictionCone& cone,
                                         const std::vector<Eigen::Vector3d>& edges,
                                         const Eigen::Vector3d& p_HO) {
  std::vector<Wrench> wrenches;
  wrenches.reserve(edges.size());
  for (const Eigen::Vector3d& g : edges) wrenches.push_back({g, (cone.apex - p_HO).cross(g)});
  return wrenches;
}

}  // namespace finemotion::contact
