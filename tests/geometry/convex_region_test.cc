// Exact half-plane intersection: known polygons, emptiness, boundedness, and membership
// checked point by point against the inequalities.

#include "geometry/convex_region.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace finemotion::geometry {
namespace {

const Box2 kBox{Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10)};

TEST(ConvexRegion, TriangleFromThreeHalfPlanes) {
  // x > 0, y > 0, x + y < 1.
  const std::vector<HalfPlane> h = {{{-1, 0}, 0}, {{0, -1}, 0}, {{1, 1}, 1}};
  const ConvexPolygon p = IntersectHalfPlanes(h, kBox);
  ASSERT_FALSE(p.empty);
  EXPECT_TRUE(p.bounded);
  EXPECT_EQ(p.vertices.size(), 3u);
  EXPECT_DOUBLE_EQ(p.area, 0.5);
  // Counter-clockwise: positive signed area from the vertices themselves.
  double twice = 0;
  for (std::size_t i = 0; i < p.vertices.size(); ++i) {
    const auto& a = p.vertices[i];
    const auto& b = p.vertices[(i + 1) % p.vertices.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_DOUBLE_EQ(twice, 1.0);
}

TEST(ConvexRegion, UnboundedWedgeIsClippedAndFlagged) {
  const std::vector<HalfPlane> h = {{{-1, 0}, 0}, {{0, -1}, 0}};  // the open first quadrant
  const ConvexPolygon p = IntersectHalfPlanes(h, kBox);
  ASSERT_FALSE(p.empty);
  EXPECT_FALSE(p.bounded);
  EXPECT_DOUBLE_EQ(p.area, 100.0);
}

TEST(ConvexRegion, EmptyAndDegenerate) {
  // x < 0 and x > 0: empty. x < 0 and x > -0 share only a line: empty (no interior).
  EXPECT_TRUE(IntersectHalfPlanes({{{1, 0}, 0}, {{-1, 0}, -1}}, kBox).empty);
  EXPECT_TRUE(IntersectHalfPlanes({{{1, 0}, 0}, {{-1, 0}, 0}}, kBox).empty);
  // Entirely outside the box.
  EXPECT_TRUE(IntersectHalfPlanes({{{-1, 0}, -20}}, kBox).empty);
}

TEST(ConvexRegion, MembershipAgreesWithTheInequalities) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<HalfPlane> h;
    for (int k = 0; k < 5; ++k) h.push_back({Eigen::Vector2d(u(rng), u(rng)), 2 + u(rng)});
    const ConvexPolygon p = IntersectHalfPlanes(h, kBox);
    for (const Eigen::Vector2d& v : p.vertices) {
      for (const HalfPlane& half : h) {
        // Vertices lie in the closure: normal . v <= offset up to one rounding of v.
        EXPECT_LE(half.normal.dot(v), half.offset + 1e-12);
      }
    }
    if (p.empty) continue;
    // The centroid of a convex polygon is inside it.
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& v : p.vertices) centroid += v;
    centroid /= static_cast<double>(p.vertices.size());
    EXPECT_TRUE(SatisfiesAll(h, centroid));
  }
}

}  // namespace
}  // namespace finemotion::geometry

namespace finemotion::geometry {
namespace {

const Box3 kUnitBox{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)};

TEST(ConvexRegion3, CornerOfTheCubeIsATetrahedron) {
  const ConvexPolyhedron p = IntersectHalfSpaces({{Eigen::Vector3d(1, 1, 1), 1}}, kUnitBox);
  ASSERT_FALSE(p.empty);
  EXPECT_DOUBLE_EQ(p.volume, 1.0 / 6);
  EXPECT_EQ(p.vertices.size(), 4u);
  EXPECT_EQ(p.faces.size(), 4u);
  EXPECT_FALSE(p.bounded);  // one half-space alone is unbounded
  // Two cuts: the box minus a slab.
  const ConvexPolyhedron slab = IntersectHalfSpaces(
      {{Eigen::Vector3d(0, 0, 1), 0.75}, {Eigen::Vector3d(0, 0, -1), -0.25}}, kUnitBox);
  EXPECT_DOUBLE_EQ(slab.volume, 0.5);
}

TEST(ConvexRegion3, BoundedSimplexAndEmptyCases) {
  // x > 0, y > 0, z > 0, x + y + z < 1 inside a larger box: bounded.
  const Box3 big{Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)};
  const std::vector<HalfSpace> simplex = {
      {{-1, 0, 0}, 0}, {{0, -1, 0}, 0}, {{0, 0, -1}, 0}, {{1, 1, 1}, 1}};
  const ConvexPolyhedron p = IntersectHalfSpaces(simplex, big);
  EXPECT_TRUE(p.bounded);
  EXPECT_DOUBLE_EQ(p.volume, 1.0 / 6);
  EXPECT_TRUE(IntersectHalfSpaces({{{1, 0, 0}, 0}, {{-1, 0, 0}, 0}}, big).empty);
  EXPECT_TRUE(IntersectHalfSpaces({{{0, 0, 0}, 0}}, big).empty);   // 0 < 0 nowhere
  EXPECT_FALSE(IntersectHalfSpaces({{{0, 0, 0}, 1}}, big).empty);  // 0 < 1 everywhere
  // A prism along z (every normal perpendicular to z) is unbounded.
  EXPECT_FALSE(
      IntersectHalfSpaces({{{-1, 0, 0}, 0}, {{0, -1, 0}, 0}, {{1, 1, 0}, 1}}, big).bounded);
}

TEST(ConvexRegion3, RandomPolyhedraAreClosedAndOutward) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  const Box3 box{Eigen::Vector3d(-3, -3, -3), Eigen::Vector3d(3, 3, 3)};
  int nonempty = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<HalfSpace> h;
    for (int k = 0; k < 7; ++k) h.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)), 1 + u(rng)});
    const ConvexPolyhedron p = IntersectHalfSpaces(h, box);
    if (p.empty) continue;
    ++nonempty;
    // Closed and outward: the area vectors of the faces sum to zero, and the divergence
    // theorem with the vertices as given reproduces the volume.
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    double six_volume = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& v : p.vertices) centroid += v;
    centroid /= static_cast<double>(p.vertices.size());
    for (const auto& f : p.faces) {
      for (std::size_t i = 1; i + 1 < f.size(); ++i) {
        const Eigen::Vector3d a = p.vertices[f[0]], b = p.vertices[f[i]], c = p.vertices[f[i + 1]];
        area += (b - a).cross(c - a);
        six_volume += (a - centroid).dot((b - centroid).cross(c - centroid));
      }
    }
    EXPECT_LT(area.norm(), 1e-9);
    EXPECT_NEAR(six_volume / 6, p.volume, 1e-9 * (1 + p.volume));
    for (const auto& v : p.vertices) {
      for (const HalfSpace& half : h) EXPECT_LE(half.normal.dot(v), half.offset + 1e-12);
    }
    EXPECT_TRUE(SatisfiesAll(h, centroid));
  }
  EXPECT_GT(nonempty, 30);
}

}  // namespace
}  // namespace finemotion::geometry
