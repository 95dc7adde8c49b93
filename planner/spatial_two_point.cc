#include "planner/spatial_two_point.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "geometry/demand.h"
#include "planner/two_point_margin.h"

namespace finemotion::planner {
namespace {

using Eigen::Vector3d;

// Points whose lateral coordinate is within this of the extreme touch too (m): ties that are
// exact in real numbers (ψ = 0, ψ = 45°) survive rounding, far below any clearance.
constexpr double kTieTolerance = 1e-12;
// Halvings of [0, 1] rad: 2^-60 rad, far below any tilt that matters.
constexpr int kBisectionSteps = 60;

// The peg's orientation: yaw γ about its axis, then the tilt θ about t = d × z.
Eigen::Matrix3d PegRotation(double tilt, double azimuth, double yaw, Vector3d& t) {
  const Vector3d d(std::cos(azimuth), std::sin(azimuth), 0);
  t = d.cross(Vector3d::UnitZ());
  return (Eigen::AngleAxisd(tilt, t) * Eigen::AngleAxisd(yaw, Vector3d::UnitZ()))
      .toRotationMatrix();
}

// The eight points that bound the box's lateral extent in the bore, relative to B, along
// one axis j of H, as lines c + s l in the depth l: the four bottom corners (s = 0) and the
// four vertical edges where they cross the mouth plane (s = e_j / e_z).
struct Extent {
  std::array<double, 8> c;
  std::array<double, 8> s;
  double At(int i, double l) const { return c[i] + s[i] * l; }
};

}  // namespace

SpatialTwoPointPose CalcCylinderTwoPointPose(double r, double R, double tilt, double azimuth) {
  FM_DEMAND(r > 0 && r < R && tilt > 0 && tilt < std::numbers::pi / 2,
            "CalcCylinderTwoPointPose: demands 0 < r < R and a tilt in (0, pi/2)");
  const PlanarTwoPointPose planar = CalcPlanarTwoPointPoseAtTilt(r, R, tilt);
  SpatialTwoPointPose pose;
  pose.tilt = tilt;
  pose.azimuth = azimuth;
  pose.depth = planar.depth;
  Vector3d t;
  pose.R_HL = PegRotation(tilt, azimuth, 0, t);
  pose.upright_axis = -t;
  const Vector3d d(std::cos(azimuth), std::sin(azimuth), 0);
  // Section coordinates (across, up) to H: across along d, up along z.
  auto to_h = [&](const Eigen::Vector2d& p) -> Vector3d {
    return p.x() * d + p.y() * Vector3d::UnitZ();
  };
  pose.p_HB = to_h(planar.bottom_centre);
  pose.AddContact({to_h(planar.corner), to_h(planar.corner_normal), 0}, false);
  pose.AddContact({to_h(planar.edge), to_h(planar.edge_normal), 0}, true);
  pose.corners_in_hole = planar.corner_in_hole;
  return pose;
}

SpatialTwoPointPose CalcBoxTwoPointPose(double a, double R, double tilt, double azimuth, double yaw,
                                        double slack) {
  FM_DEMAND(a > 0 && a < R && tilt > 0 && tilt < std::numbers::pi / 2 && slack >= 0 && slack <= 1 &&
                std::isfinite(azimuth) && std::isfinite(yaw),
            "CalcBoxTwoPointPose: demands 0 < a < R, a tilt in (0, pi/2) and a slack in [0, 1]");
  SpatialTwoPointPose pose;
  pose.tilt = tilt;
  pose.azimuth = azimuth;
  pose.yaw = yaw;
  Vector3d t;
  pose.R_HL = PegRotation(tilt, azimuth, yaw, t);
  pose.upright_axis = -t;
  const Vector3d e = pose.R_HL.col(2);  // the peg's axis, e_z = cos θ > 0
  std::array<Vector3d, 4> corner;       // bottom corners relative to B, in H
  for (int k = 0; k < 4; ++k) {
    corner[k] = pose.R_HL * Vector3d(k & 1 ? -a : a, k & 2 ? -a : a, 0);
  }
  // Along axis j: corner k's coordinate, and its vertical edge's where it crosses z = 0,
  // B + corner + σ e with σ = (l − corner_z) / e_z.
  std::array<Extent, 2> extent;
  double highest_corner = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) highest_corner = std::max(highest_corner, corner[k].z());
  for (int j = 0; j < 2; ++j) {
    const double g = e(j) / e.z();
    for (int k = 0; k < 4; ++k) {
      extent[j].c[k] = corner[k](j);
      extent[j].s[k] = 0;
      extent[j].c[4 + k] = corner[k](j) - g * corner[k].z();
      extent[j].s[4 + k] = g;
    }
  }
  // The jam depth along j: the spread of the eight lines reaches 2R. The corners' spread
  // and the section's are constant in l; only corner-to-section pairs grow, at |g|.
  std::array<double, 2> jam;
  for (int j = 0; j < 2; ++j) {
    const Extent& x = extent[j];
    const double g = x.s[4];
    const auto [bottom_lo, bottom_hi] = std::minmax_element(x.c.begin(), x.c.begin() + 4);
    const auto [mouth_lo, mouth_hi] = std::minmax_element(x.c.begin() + 4, x.c.end());
    if (*bottom_hi - *bottom_lo > 2 * R || *mouth_hi - *mouth_lo > 2 * R) pose.fits = false;
    if (g < 0) {
      jam[j] = (2 * R - *bottom_hi + *mouth_lo) / -g;  // bottom at +R, section at −R
    } else if (g > 0) {
      jam[j] = (2 * R - *mouth_hi + *bottom_lo) / g;
    } else {
      jam[j] = std::numeric_limits<double>::infinity();  // never pinned along j
    }
  }
  const double l = std::min(jam[0], jam[1]);
  FM_DEMAND(std::isfinite(l), "CalcBoxTwoPointPose: a tilted peg always jams");
  pose.depth = l;
  pose.corners_in_hole = l > highest_corner;
  // B's lateral position: pinned along a jammed axis, `slack` of the free interval along a
  // free one.
  for (int j = 0; j < 2; ++j) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < 8; ++i) {
      lo = std::min(lo, extent[j].At(i, l));
      hi = std::max(hi, extent[j].At(i, l));
    }
    const double from = -R - lo, to = R - hi;  // B_j in [from, to]; from == to when jammed
    pose.p_HB(j) = jam[j] <= l + kTieTolerance ? 0.5 * (from + to) : from + slack * (to - from);
  }
  pose.p_HB.z() = -l;
  // The contacts of every jammed axis: the points at its extremes.
  for (int j = 0; j < 2; ++j) {
    if (!(jam[j] <= l + kTieTolerance)) continue;
    const Vector3d axis = Vector3d::Unit(j);
    const Vector3d mouth_edge = Vector3d::Unit(1 - j);  // the mouth's edges along the other axis
    for (int i = 0; i < 8; ++i) {
      const double x = pose.p_HB(j) + extent[j].At(i, l);
      const int side = x >= R - kTieTolerance ? 1 : x <= -R + kTieTolerance ? -1 : 0;
      if (side == 0) continue;
      const int k = i % 4;
      if (i < 4) {  // a bottom corner on the wall x_j = side R
        pose.AddContact({pose.p_HB + corner[k], -side * axis, 0}, false);
      } else {  // a vertical edge on the mouth edge x_j = side R, z = 0
        Vector3d p = pose.p_HB + corner[k] + (l - corner[k].z()) / e.z() * e;
        p.z() = 0;  // on the mouth plane exactly
        Vector3d n = mouth_edge.cross(e).normalized();
        if (n(j) * side > 0) n = -n;  // onto the peg: away from the wall at side R
        pose.AddContact({p, n, 0}, true);
      }
    }
  }
  return pose;
}

double CalcBoxTiltAtJamDepth(double a, double R, double depth, double yaw) {
  FM_DEMAND(a > 0 && a < R && depth > 0 && std::isfinite(depth),
            "CalcBoxTiltAtJamDepth: demands 0 < a < R and a positive depth");
  // The jam depth falls from +inf (no tilt) through `depth`; a tilt of 1 rad jams well above
  // any mouth a fitting box could pass.
  double lo = 0, hi = 1;
  FM_DEMAND(CalcBoxTwoPointPose(a, R, hi, 0, yaw, 0.5).depth < depth,
            "CalcBoxTiltAtJamDepth: no tilt jams that shallow");
  for (int i = 0; i < kBisectionSteps; ++i) {
    const double mid = 0.5 * (lo + hi);
    (CalcBoxTwoPointPose(a, R, mid, 0, yaw, 0.5).depth > depth ? lo : hi) = mid;
  }
  return hi;
}

double SpatialTwoPointMargin(const SpatialTwoPointPose& pose, double mu, double widening,
                             const Eigen::Vector3d& p_LO) {
  const double phi = std::atan(mu);
  FM_DEMAND(mu >= 0 && widening >= 0 && phi + widening < std::numbers::pi / 2,
            "SpatialTwoPointMargin: friction and widening must leave the cone below 90 deg");
  const Vector3d O = pose.ToHole(p_LO);
  // The two half-angles' cosines and sines, once: cos φ = 1/√(1 + μ²), sin φ = μ cos φ, and
  // the widened φ + w by the angle-sum formulas.
  const double cos_phi = 1 / std::sqrt(1 + mu * mu), sin_phi = mu * cos_phi;
  const double cos_w = std::cos(widening), sin_w = std::sin(widening);
  const double cos_wide = cos_phi * cos_w - sin_phi * sin_w;
  const double sin_wide = sin_phi * cos_w + cos_phi * sin_w;
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < pose.contact_count; ++i) {
    const bool wide = pose.peg_normal[i];
    margin = std::min(margin, ContactMomentMargin(pose.contact[i], wide ? cos_wide : cos_phi,
                                                  wide ? sin_wide : sin_phi, pose.upright_axis, O));
  }
  return margin;
}

}  // namespace finemotion::planner
