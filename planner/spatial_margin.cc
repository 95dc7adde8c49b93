#include "planner/spatial_margin.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace finemotion::planner {

double ContactMomentMargin(const SpatialContact& contact, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& O) {
  const Eigen::Vector3d v = a.cross(contact.point - O);
  const double along = contact.normal.dot(v);
  const double across = contact.normal.cross(v).norm();
  // α from atan2 (accurate at any angle, unlike acos near 0 and π); |v| = hypot(along,
  // across) for a unit normal.
  const double alpha = std::atan2(across, along);
  const double worst = std::min(alpha + contact.half_angle, std::numbers::pi);
  return std::hypot(along, across) * std::cos(worst);
}

double ContactMomentMargin(const SpatialContact& contact, double cos_half_angle,
                           double sin_half_angle, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& O) {
  const Eigen::Vector3d v = a.cross(contact.point - O);
  const double along = contact.normal.dot(v);
  const double across = contact.normal.cross(v).norm();
  const double length = std::sqrt(along * along + across * across);
  // α + φ ≤ π iff cos α ≥ −cos φ, i.e. along ≥ −|v| cos φ.
  if (along < -length * cos_half_angle) return -length;
  return along * cos_half_angle - across * sin_half_angle;
}

double SpatialMomentMargin(std::span<const SpatialContact> contacts, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& O) {
  double margin = std::numeric_limits<double>::infinity();
  for (const SpatialContact& c : contacts) margin = std::min(margin, ContactMomentMargin(c, a, O));
  return margin;
}

}  // namespace finemotion::planner
