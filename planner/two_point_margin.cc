#include "planner/two_point_margin.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "geometry/demand.h"
#include "planner/whitney.h"

namespace finemotion::planner {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

Eigen::Vector2d Turn(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// The clockwise moment about O of unit forces along the two edges of the cone at P.
double ConeMargin(const Eigen::Vector2d& P, const Eigen::Vector2d& normal, double half_angle,
                  const Eigen::Vector2d& O) {
  const Eigen::Vector2d arm = P - O;
  return std::min(-Cross(arm, Turn(normal, half_angle)), -Cross(arm, Turn(normal, -half_angle)));
}

}  // namespace

Eigen::Vector2d PlanarTwoPointPose::ToHole(const Eigen::Vector2d& p_LO) const {
  const double c = std::cos(tilt), s = std::sin(tilt);
  return bottom_centre + p_LO.x() * Eigen::Vector2d(c, s) + p_LO.y() * Eigen::Vector2d(-s, c);
}

namespace {

PlanarTwoPointPose MakePose(double r, double R, double tilt, double depth) {
  PlanarTwoPointPose pose;
  pose.tilt = tilt;
  pose.depth = depth;
  const double c = std::cos(tilt), s = std::sin(tilt);
  pose.bottom_centre = {R - r * c, -depth};  // A = B + r (cos θ, sin θ) lies on x = R
  pose.corner = pose.bottom_centre + r * Eigen::Vector2d(c, s);
  pose.edge = {-R, 0};
  pose.corner_normal = {-1, 0};
  pose.edge_normal = {c, s};
  pose.corner_in_hole = pose.corner.y() < 0;
  return pose;
}

}  // namespace

PlanarTwoPointPose CalcPlanarTwoPointPose(double r, double R, double depth) {
  FM_DEMAND(r > 0 && r < R && depth > 0 && std::isfinite(depth),
            "CalcPlanarTwoPointPose: demands 0 < r < R and a positive depth");
  return MakePose(r, R, CalcTwoPointContactAtDepth(r, R, depth).tilt, depth);
}

PlanarTwoPointPose CalcPlanarTwoPointPoseAtTilt(double r, double R, double tilt) {
  FM_DEMAND(r > 0 && r < R && tilt > 0 && tilt < std::numbers::pi / 2,
            "CalcPlanarTwoPointPoseAtTilt: demands 0 < r < R and a tilt in (0, pi/2)");
  return MakePose(r, R, tilt, CalcTwoPointContactAtTilt(r, R, tilt)->depth);
}

double PlanarTwoPointMargin(const PlanarTwoPointPose& pose, double mu, double widening,
                            const Eigen::Vector2d& p_LO) {
  const double phi = std::atan(mu);
  FM_DEMAND(mu >= 0 && widening >= 0 && phi + widening < std::numbers::pi / 2,
            "PlanarTwoPointMargin: friction and widening must leave the cone below 90 deg");
  const Eigen::Vector2d O = pose.ToHole(p_LO);
  return std::min(ConeMargin(pose.corner, pose.corner_normal, phi, O),
                  ConeMargin(pose.edge, pose.edge_normal, phi + widening, O));
}

}  // namespace finemotion::planner
