// The 3D moment margin and the jam contacts of a tilted peg, against independent
// constructions: a dense sample of each friction cone for the closed-form least moment, the
// planar margin (planner/two_point_margin.h) where the problem is planar, and for the box a
// bisection on the depth with a feasibility test built from the box's vertices and a
// line–plane intersection.

#include "planner/spatial_two_point.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "planner/spatial_margin.h"
#include "planner/two_point_margin.h"
#include "planner/whitney.h"

namespace finemotion::planner {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kGeomTol = 1e-13;  // m: a few ulps of 1e-2 m numbers, through trig

// min over unit f in the cone of f · (a × (P − O)), sampled: the cone's boundary circle on
// a fine grid, its axis, and −v̂ when it lies inside the cone (the least value of f · v over
// unit f is at −v̂ if the cone holds it, else on the boundary).
double SampledMargin(const SpatialContact& c, const Vector3d& a, const Vector3d& O, int n) {
  const Vector3d v = a.cross(c.point - O);
  const Vector3d u1 = c.normal.unitOrthogonal(), u2 = c.normal.cross(u1);
  double best = c.normal.dot(v);
  if (v.norm() > 0 && c.normal.dot(-v.normalized()) >= std::cos(c.half_angle)) best = -v.norm();
  for (int i = 0; i < n; ++i) {
    const double b = 2 * kPi * i / n;
    const Vector3d f = std::cos(c.half_angle) * c.normal +
                       std::sin(c.half_angle) * (std::cos(b) * u1 + std::sin(b) * u2);
    best = std::min(best, f.dot(v));
  }
  return best;
}

TEST(SpatialMomentMargin, IsTheLeastMomentOverTheCone) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto unit = [&] { return Vector3d(u(rng), u(rng), u(rng)).normalized(); };
  constexpr int kSamples = 20000;
  for (int trial = 0; trial < 200; ++trial) {
    SpatialContact c{0.01 * Vector3d(u(rng), u(rng), u(rng)), unit(), 0.7 * (u(rng) + 1)};
    const Vector3d a = unit(), O = 0.01 * Vector3d(u(rng), u(rng), u(rng));
    const double closed = ContactMomentMargin(c, a, O);
    // The trigonometry-free form is the same number.
    EXPECT_NEAR(ContactMomentMargin(c, std::cos(c.half_angle), std::sin(c.half_angle), a, O),
                closed, 1e-16)
        << trial;
    const double sampled = SampledMargin(c, a, O, kSamples);
    const double scale = a.cross(c.point - O).norm();
    // The sample can only miss the minimiser by the grid's angle: (π / n)² / 2 relative.
    EXPECT_LE(closed, sampled + 1e-15) << trial;
    EXPECT_GE(closed, sampled - 1e-7 * scale) << trial;
  }
}

TEST(SpatialMomentMargin, MinimumOverContactsAndEmptySet) {
  const SpatialContact c1{Vector3d(0.01, 0, 0), Vector3d(-1, 0, 0), 0.1};
  const SpatialContact c2{Vector3d(-0.01, 0, 0.01), Vector3d(1, 0, 0), 0.1};
  const Vector3d a = Vector3d::UnitY(), O(0, 0, 0.005);
  const std::array<SpatialContact, 2> both = {c1, c2};
  EXPECT_DOUBLE_EQ(SpatialMomentMargin(both, a, O),
                   std::min(ContactMomentMargin(c1, a, O), ContactMomentMargin(c2, a, O)));
  EXPECT_TRUE(std::isinf(SpatialMomentMargin(std::span<const SpatialContact>(), a, O)));
}

// The planar margin takes the cone's two edges, the spatial one the whole cone: they agree
// wherever the margin is positive (the edges then bound every reaction) and have the same
// sign elsewhere, where the circular cone may hold a reaction straight against the turn.
TEST(CylinderTwoPointPose, EqualsThePlanarMarginInThePlaneOfTilt) {
  const double r = 0.01, R = 0.01005;
  for (double tilt : {0.001, 0.004, 0.008}) {
    const PlanarTwoPointPose planar = CalcPlanarTwoPointPoseAtTilt(r, R, tilt);
    const SpatialTwoPointPose spatial = CalcCylinderTwoPointPose(r, R, tilt, 0);
    EXPECT_NEAR(spatial.depth, planar.depth, kGeomTol);
    for (double mu : {0.0, 0.2, 0.5}) {
      for (double w : {0.0, 0.01}) {
        for (const Eigen::Vector2d& O :
             {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0.006), Eigen::Vector2d(0.004, 0.02),
              Eigen::Vector2d(-0.01, 0.03)}) {
          const double m3 = SpatialTwoPointMargin(spatial, mu, w, Vector3d(O.x(), 0, O.y()));
          const double m2 = PlanarTwoPointMargin(planar, mu, w, O);
          if (m2 >= 0) {
            EXPECT_NEAR(m3, m2, kGeomTol) << tilt << " " << mu << " " << w;
          } else {
            EXPECT_LE(m3, m2 + kGeomTol) << tilt << " " << mu << " " << w;
            EXPECT_LT(m3, 0);
          }
        }
      }
    }
  }
}

TEST(CylinderTwoPointPose, OnTheAxisTheAzimuthDoesNotMatter) {
  const double r = 0.01, R = 0.01002;
  const SpatialTwoPointPose at0 = CalcCylinderTwoPointPose(r, R, 0.003, 0);
  for (double psi : {0.3, 1.7, 4.0}) {
    const SpatialTwoPointPose turned = CalcCylinderTwoPointPose(r, R, 0.003, psi);
    for (double z : {0.0, 0.004, 0.02}) {
      EXPECT_NEAR(SpatialTwoPointMargin(turned, 0.3, 0.005, Vector3d(0, 0, z)),
                  SpatialTwoPointMargin(at0, 0.3, 0.005, Vector3d(0, 0, z)), kGeomTol);
    }
  }
}

// Independent feasibility of a box (half-width a, length `length`) with orientation R_HL
// at depth l: the four vertical edges from the box's eight vertices, cut by the mouth plane
// with a line–plane intersection, and the bottom vertices; some lateral position fits them
// all inside [−R, R]² iff the spread along x and along y is at most 2R.
bool Fits(const Eigen::Matrix3d& R_HL, double a, double length, double R, double l) {
  double lo[2] = {1, 1}, hi[2] = {-1, -1};
  auto add = [&](const Vector3d& p) {
    for (int j = 0; j < 2; ++j) lo[j] = std::min(lo[j], p(j)), hi[j] = std::max(hi[j], p(j));
  };
  for (double sx : {-a, a}) {
    for (double sy : {-a, a}) {
      const Vector3d bottom = Vector3d(0, 0, -l) + R_HL * Vector3d(sx, sy, 0);
      const Vector3d top = Vector3d(0, 0, -l) + R_HL * Vector3d(sx, sy, length);
      add(bottom);
      const double s = -bottom.z() / (top.z() - bottom.z());
      add(bottom + s * (top - bottom));
    }
  }
  return hi[0] - lo[0] <= 2 * R && hi[1] - lo[1] <= 2 * R;
}

TEST(BoxTwoPointPose, JamsAtTheDeepestDepthThatFits) {
  const double a = 0.01, R = 0.01005, length = 1.0;  // long: it reaches the mouth
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 100; ++trial) {
    const double tilt = 0.001 + 0.007 * u(rng), psi = 2 * kPi * u(rng);
    const double yaw = 0.003 * (2 * u(rng) - 1), slack = u(rng);
    const SpatialTwoPointPose pose = CalcBoxTwoPointPose(a, R, tilt, psi, yaw, slack);
    ASSERT_TRUE(pose.fits);
    ASSERT_TRUE(pose.corners_in_hole);
    // Bisection on the independent test: fits above the jam, not below it.
    double lo = 0.001, hi = 0.5;
    ASSERT_TRUE(Fits(pose.R_HL, a, length, R, lo));
    ASSERT_FALSE(Fits(pose.R_HL, a, length, R, hi));
    for (int i = 0; i < 80; ++i) {
      const double mid = 0.5 * (lo + hi);
      (Fits(pose.R_HL, a, length, R, mid) ? lo : hi) = mid;
    }
    EXPECT_NEAR(pose.depth, lo, 1e-11) << trial;
    EXPECT_NEAR(pose.p_HB.z(), -pose.depth, 0);
    // Every contact is on a wall (below the mouth) or on a mouth edge, and every bottom
    // corner is inside the bore.
    ASSERT_GE(pose.contacts().size(), 2u);
    for (std::size_t i = 0; i < pose.contacts().size(); ++i) {
      const SpatialContact& c = pose.contacts()[i];
      const double edge = std::max(std::abs(c.point.x()), std::abs(c.point.y()));
      EXPECT_NEAR(edge, R, 1e-12);
      EXPECT_NEAR(c.normal.norm(), 1, 1e-15);
      if (pose.peg_normal[i]) {
        EXPECT_EQ(c.point.z(), 0);
        // The normal is perpendicular to the peg's axis and to the mouth edge.
        EXPECT_NEAR(c.normal.dot(pose.R_HL.col(2)), 0, 1e-15);
      } else {
        EXPECT_LT(c.point.z(), 0);
      }
      // Onto the peg: the peg's centre line at the contact's height is on the normal's side.
      EXPECT_LT(c.normal.head<2>().dot(c.point.head<2>()), 0) << trial;
    }
    for (double sx : {-a, a}) {
      for (double sy : {-a, a}) {
        const Vector3d corner = pose.ToHole(Vector3d(sx, sy, 0));
        EXPECT_LE(std::max(std::abs(corner.x()), std::abs(corner.y())), R + 1e-12);
      }
    }
  }
}

TEST(BoxTwoPointPose, TiltedAboutASideIsThePlanarSection) {
  const double a = 0.01, R = 0.01005;
  for (double tilt : {0.001, 0.0035}) {
    const PlanarTwoPointPose planar = CalcPlanarTwoPointPoseAtTilt(a, R, tilt);
    const SpatialTwoPointPose box = CalcBoxTwoPointPose(a, R, tilt, 0, 0, 0.5);
    EXPECT_NEAR(box.depth, planar.depth, kGeomTol);
    // A bottom edge on the wall and a face on the mouth edge: the four end points.
    EXPECT_EQ(box.contacts().size(), 4u);
    for (double z : {0.0, 0.005, 0.03}) {
      EXPECT_NEAR(SpatialTwoPointMargin(box, 0.2, 0.003, Vector3d(0, 0, z)),
                  PlanarTwoPointMargin(planar, 0.2, 0.003, Eigen::Vector2d(0, z)), kGeomTol);
    }
  }
}

TEST(BoxTwoPointPose, AlongADiagonalBothWallsTouch) {
  const SpatialTwoPointPose pose = CalcBoxTwoPointPose(0.01, 0.01005, 0.002, kPi / 4, 0, 0.5);
  // The leading corner on both walls x = R and y = R, two vertical edges on both mouth edges.
  int on_wall = 0, on_mouth = 0;
  for (std::size_t i = 0; i < pose.contacts().size(); ++i)
    (pose.peg_normal[i] ? on_mouth : on_wall)++;
  EXPECT_EQ(on_wall, 2);
  EXPECT_GE(on_mouth, 1);
  EXPECT_GE(pose.contacts().size(), 3u);
}

TEST(BoxTwoPointPose, OffASideTheMarginIsNotThePlanarOne) {
  // Tilted off the side axis the contacts leave the plane of tilt: the 3D analysis sees what
  // the section cannot. The margin about the same O differs.
  const double a = 0.01, R = 0.01005, tilt = 0.003;
  const PlanarTwoPointPose planar = CalcPlanarTwoPointPoseAtTilt(a, R, tilt);
  const SpatialTwoPointPose box = CalcBoxTwoPointPose(a, R, tilt, 0.3, 0, 0.5);
  EXPECT_GT(std::abs(SpatialTwoPointMargin(box, 0.2, 0, Vector3d(0, 0, 0.01)) -
                     PlanarTwoPointMargin(planar, 0.2, 0, Eigen::Vector2d(0, 0.01))),
            1e-5);
}

}  // namespace
}  // namespace finemotion::planner
