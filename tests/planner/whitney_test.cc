// Whitney's quasi-static results, checked against an independent construction of the
// contact geometry (peg corners and sides placed in the hole frame) and against each other.

#include "planner/whitney.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace finemotion::planner {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Geometry is built from ~1e-2 m numbers: 1e-15 m is a few ulps at that scale.
constexpr double kGeomTol = 1e-14;

struct Placed {
  Eigen::Vector2d touching_corner;  // the bottom corner on the wall x = +R
  Eigen::Vector2d side_point;       // where the left side meets the line through K
  double distance_K_to_side = 0;    // signed distance from K = (-R, 0) to the left side
  double s_along_side = 0;          // K's coordinate along the left side from the bottom
};

// Places a peg of half-width r tilted counter-clockwise by theta, bottom centre at depth l,
// with its touching corner on x = +R, and measures where K = (-R, 0) is relative to it.
Placed Place(double r, double R, double theta, double l) {
  const Eigen::Vector2d axis(-std::sin(theta), std::cos(theta));   // up the peg
  const Eigen::Vector2d across(std::cos(theta), std::sin(theta));  // peg's +x
  // Bottom-right corner at x = R and depth l - r sin(theta) by construction of the centre.
  const Eigen::Vector2d centre(R - r * std::cos(theta), -l);
  Placed p;
  p.touching_corner = centre + r * across;
  const Eigen::Vector2d left_bottom = centre - r * across;
  const Eigen::Vector2d K(-R, 0.0);
  p.distance_K_to_side = (K - left_bottom).dot(-across);  // > 0: K outside the peg
  p.s_along_side = (K - left_bottom).dot(axis);
  return p;
}

TEST(TwoPointContact, PegPlacedFromTheResultTouchesBothPoints) {
  const double r = 10e-3, R = 10.02e-3;
  for (double depth : {0.5e-3, 2e-3, 10e-3, 30e-3}) {
    const TwoPointContact c = CalcTwoPointContactAtDepth(r, R, depth);
    const Placed p = Place(r, R, c.tilt, depth);
    EXPECT_NEAR(p.touching_corner.x(), R, kGeomTol);
    EXPECT_NEAR(p.touching_corner.y(), -c.corner_depth, kGeomTol);
    EXPECT_NEAR(p.distance_K_to_side, 0.0, kGeomTol) << "K must lie on the side";
    EXPECT_NEAR(p.s_along_side, c.contact_length, kGeomTol);
  }
}

TEST(TwoPointContact, AgreesWithTheContactLengthForm) {
  // D = d cos(theta) + s sin(theta), the other exact planar form.
  const double r = 10e-3, R = 10.02e-3;
  for (double depth : {1e-3, 5e-3, 25e-3}) {
    const TwoPointContact c = CalcTwoPointContactAtDepth(r, R, depth);
    EXPECT_NEAR(2 * r * std::cos(c.tilt) + c.contact_length * std::sin(c.tilt), 2 * R, kGeomTol);
    EXPECT_TRUE(c.corner_in_hole);
  }
}

TEST(TwoPointContact, SmallAngleForm) {
  // l theta ~ D - d when theta is small; the relative error is O(theta).
  const double r = 10e-3, R = 10.02e-3, depth = 30e-3;
  const TwoPointContact c = CalcTwoPointContactAtDepth(r, R, depth);
  EXPECT_NEAR(depth * c.tilt / (2 * (R - r)), 1.0, 2 * c.tilt);
}

TEST(TwoPointContact, TiltAndDepthAreInverse) {
  const double r = 10e-3, R = 10.02e-3;
  for (double theta : {0.1 * kDeg, 0.5 * kDeg, 1 * kDeg}) {
    const std::optional<TwoPointContact> at_tilt = CalcTwoPointContactAtTilt(r, R, theta);
    ASSERT_TRUE(at_tilt.has_value());
    const TwoPointContact at_depth = CalcTwoPointContactAtDepth(r, R, at_tilt->depth);
    EXPECT_NEAR(at_depth.tilt, theta, 1e-12 * theta);
  }
  EXPECT_FALSE(CalcTwoPointContactAtTilt(r, R, 0.0).has_value());
}

TEST(TwoPointContact, ShallowContactHasItsCornerAboveTheMouth) {
  // At l = 0 the relation's root puts the touching corner above the mouth: no real contact.
  const TwoPointContact c = CalcTwoPointContactAtDepth(10e-3, 10.02e-3, 0.0);
  EXPECT_FALSE(c.corner_in_hole);
  EXPECT_LT(c.corner_depth, 0.0);
}

TEST(Wedging, ConditionAndSmallAngleOnset) {
  const double r = 10e-3, R = 10.02e-3, mu = 0.3, D = 2 * R;
  EXPECT_TRUE(CanWedge(0.99 * mu * D, R, mu));
  EXPECT_FALSE(CanWedge(1.01 * mu * D, R, mu));
  const WedgingCheck w = CalcWedgingCheck(r, R, mu);
  EXPECT_DOUBLE_EQ(w.max_depth, mu * D);
  // An initial tilt just above c/mu meets two-point contact shallower than mu D, just below
  // it deeper (small-angle onset; here theta ~ 0.4 deg, so the small-angle form holds).
  const double above = CalcTwoPointContactAtTilt(r, R, 1.02 * w.onset_tilt)->depth;
  const double below = CalcTwoPointContactAtTilt(r, R, 0.98 * w.onset_tilt)->depth;
  EXPECT_TRUE(CanWedge(above, R, mu));
  EXPECT_FALSE(CanWedge(below, R, mu));
}

// Point in a convex counter-clockwise polygon, strictly: a second implementation of the
// no-jam test, from the vertices alone.
bool InsideConvex(const std::array<Eigen::Vector2d, 4>& v, const Eigen::Vector2d& p) {
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d e = v[(k + 1) % 4] - v[k];
    const Eigen::Vector2d q = p - v[k];
    if (e.x() * q.y() - e.y() * q.x() <= 0) return false;
  }
  return true;
}

TEST(JammingDiagram, VerticesAndRegionAgree) {
  const double r = 10e-3, mu = 0.3, depth = 20e-3;
  const JammingDiagram j = CalcJammingDiagram(r, mu, depth);
  EXPECT_DOUBLE_EQ(j.lambda, depth / (mu * 2 * r));
  // Each vertex lies on two of the boundary lines.
  for (const Eigen::Vector2d& v : j.vertices) {
    EXPECT_NEAR(std::abs(v.x()), 1 / mu, 1e-12);
    EXPECT_NEAR(std::abs(v.y() + mu * (1 + j.lambda) * v.x()), j.lambda, 1e-12);
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> fx(-4, 4), m(-15, 15);
  int inside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d p(fx(rng), m(rng));
    const bool free = IsJamFree(j, p.x(), p.y());
    ASSERT_EQ(free, InsideConvex(j.vertices, p)) << p.transpose();
    inside += free;
  }
  EXPECT_GT(inside, 1000);  // the sample did test the inside
}

}  // namespace
}  // namespace finemotion::planner
