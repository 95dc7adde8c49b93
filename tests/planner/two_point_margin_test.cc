// The two-point moment margin against an independent construction: the rotation-zone
// half-planes of contact/ (contact::RotationZoneHalfPlanes over contact::MakeFrictionCone),
// whose signed distances must equal the margin, and the wedging limit of Whitney's analysis.

#include "planner/two_point_margin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "contact/friction_cone.h"
#include "contact/rotation_zone.h"

namespace finemotion::planner {
namespace {

constexpr double kGeomTol = 1e-13;  // m: a few ulps of 1e-2 m numbers, through trig

std::vector<contact::ContactPoint> Contacts(const PlanarTwoPointPose& pose) {
  contact::ContactPoint a, k;
  a.p_HC << pose.corner, 0;
  a.nhat_H << pose.corner_normal, 0;
  a.normal_on_peg = false;  // the wall's normal
  k.p_HC << pose.edge, 0;
  k.nhat_H << pose.edge_normal, 0;
  k.normal_on_peg = true;  // the peg side's normal: widened by θ_u
  return {a, k};
}

TEST(PlanarTwoPointPose, SatisfiesTheContactGeometry) {
  const double r = 0.01, R = 0.01002;
  for (double depth : {0.001, 0.005, 0.02}) {
    const PlanarTwoPointPose pose = CalcPlanarTwoPointPose(r, R, depth);
    EXPECT_NEAR(pose.corner.x(), R, kGeomTol);
    // K lies on the left side: the line through B − r e along the axis a.
    const Eigen::Vector2d e(std::cos(pose.tilt), std::sin(pose.tilt));
    const Eigen::Vector2d left = pose.bottom_centre - r * e;
    EXPECT_NEAR((pose.edge - left).dot(e), 0, kGeomTol) << depth;
    EXPECT_NEAR(pose.ToHole(Eigen::Vector2d(r, 0)).x(), R, kGeomTol);
    EXPECT_TRUE(pose.corner_in_hole);
    // The closed form at that tilt gives the same pose.
    const PlanarTwoPointPose again = CalcPlanarTwoPointPoseAtTilt(r, R, pose.tilt);
    EXPECT_NEAR(again.depth, depth, 1e-12);
    EXPECT_NEAR((again.bottom_centre - pose.bottom_centre).norm(), 0, 1e-12);
  }
}

TEST(PlanarTwoPointMargin, EqualsTheSignedDistanceToTheZoneHalfPlanes) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> depth(0.002, 0.03), mu(0.05, 0.8), wid(0, 0.02),
      ox(-0.01, 0.01), oy(-0.01, 0.05);
  const double r = 0.01, R = 0.0101;
  int inside = 0, outside = 0;
  for (int k = 0; k < 500; ++k) {
    const PlanarTwoPointPose pose = CalcPlanarTwoPointPose(r, R, depth(rng));
    const double m = mu(rng), w = wid(rng);
    const Eigen::Vector2d p_LO(ox(rng), oy(rng));
    const double margin = PlanarTwoPointMargin(pose, m, w, p_LO);
    std::vector<contact::FrictionCone> cones;
    for (const contact::ContactPoint& c : Contacts(pose)) {
      cones.push_back(contact::MakeFrictionCone(c, m, w));
    }
    const Eigen::Vector2d O = pose.ToHole(p_LO);
    double distance = std::numeric_limits<double>::infinity();
    for (const geometry::HalfPlane& h :
         contact::RotationZoneHalfPlanes(cones, contact::RotationSense::kCw)) {
      distance = std::min(distance, (h.offset - h.normal.dot(O)) / h.normal.norm());
    }
    EXPECT_NEAR(margin, distance, kGeomTol);
    (margin > 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, 50);  // both outcomes were exercised
  EXPECT_GT(outside, 50);
}

TEST(PlanarTwoPointMargin, TheZoneOpensOnlyBeyondTheWedgingDepth) {
  // Small-angle form (PHYSICS.md §8, and the derivation in docs/planning.md): on the peg
  // axis the best O has margin ≈ (l/2 − μR) cos φ, which is positive iff l > μ D = 2 μ R,
  // Whitney's no-wedging condition. Scan O along the axis and compare the best margin.
  const double r = 0.01, R = 0.01002, mu = 0.3;
  for (double depth : {0.002, 0.004, 0.008, 0.02}) {
    const PlanarTwoPointPose pose = CalcPlanarTwoPointPose(r, R, depth);
    double best = -std::numeric_limits<double>::infinity();
    for (double y = -0.02; y <= 0.05; y += 1e-6) {
      best = std::max(best, PlanarTwoPointMargin(pose, mu, 0, Eigen::Vector2d(0, y)));
    }
    const double expected = (0.5 * depth - mu * R) * std::cos(std::atan(mu));
    // The small-angle form neglects terms of order r θ and μ r θ (θ ~ 2 c_r / l).
    EXPECT_NEAR(best, expected, 2e-5) << depth;
    EXPECT_EQ(best > 0, depth > 2 * mu * R) << depth;
  }
}

TEST(PlanarTwoPointMargin, WideningAndFrictionOnlyShrinkIt) {
  // Wider cones can only remove points from the zone: never a larger margin, and a smaller
  // one wherever the widened cone's edge is the nearest (near K: O high on the axis).
  const PlanarTwoPointPose pose = CalcPlanarTwoPointPose(0.01, 0.0101, 0.02);
  int smaller_mu = 0, smaller_widening = 0;
  for (double y = 0; y <= 0.02; y += 0.001) {
    const Eigen::Vector2d p_LO(0, y);
    const double base = PlanarTwoPointMargin(pose, 0.2, 0, p_LO);
    const double more_mu = PlanarTwoPointMargin(pose, 0.3, 0, p_LO);
    const double widened = PlanarTwoPointMargin(pose, 0.2, 0.01, p_LO);
    EXPECT_LE(more_mu, base);
    EXPECT_LE(widened, base);
    smaller_mu += more_mu < base;
    smaller_widening += widened < base;
  }
  EXPECT_GT(smaller_mu, 10);
  EXPECT_GT(smaller_widening, 3);
}

}  // namespace
}  // namespace finemotion::planner
