// Friction cones: edges at the right angle, widening by theta_u only for peg normals,
// polyhedral cones inside / around the circular one, wrench generators = r x f.

#include "contact/friction_cone.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace finemotion::contact {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTol = 1e-14;  // unit vectors and angles: a few ulps

ContactPoint Contact(const Eigen::Vector3d& n, bool on_peg) {
  ContactPoint c;
  c.p_HC = Eigen::Vector3d(0.01, -0.002, 0);
  c.nhat_H = n;
  c.normal_on_peg = on_peg;
  return c;
}

TEST(FrictionCone, HalfAngleAndWidening) {
  const double mu = 0.3, theta_u = 0.5 * kDeg;
  EXPECT_NEAR(MakeFrictionCone(Contact({-1, 0, 0}, false), mu, theta_u).half_angle, std::atan(mu),
              kTol);
  EXPECT_NEAR(MakeFrictionCone(Contact({-1, 0, 0}, true), mu, theta_u).half_angle,
              std::atan(mu) + theta_u, kTol);
}

TEST(FrictionCone, PlanarEdgesAreNPlusMinusMuT) {
  const double mu = 0.3;
  const FrictionCone cone = MakeFrictionCone(Contact({0, 1, 0}, false), mu, 0);
  const auto edges = PlanarConeEdges(cone);
  ASSERT_EQ(edges.size(), 2u);
  // n = +y, t = +x: n + mu t turned counter-clockwise from n is (-mu, 1) normalised.
  const Eigen::Vector3d plus = Eigen::Vector3d(-mu, 1, 0).normalized();
  const Eigen::Vector3d minus = Eigen::Vector3d(mu, 1, 0).normalized();
  EXPECT_NEAR((edges[0] - plus).norm(), 0, kTol);
  EXPECT_NEAR((edges[1] - minus).norm(), 0, kTol);
  EXPECT_TRUE(InCircularCone(cone, edges[0]));
  EXPECT_FALSE(InCircularCone(cone, Eigen::Vector3d(-0.31, 1, 0)));
}

TEST(FrictionCone, PolyhedralCones) {
  const FrictionCone cone =
      MakeFrictionCone(Contact(Eigen::Vector3d(1, 2, 3).normalized(), false), 0.4, 0);
  for (int k : {3, 4, 8}) {
    const auto inner = PolyhedralConeEdges(cone, k, ConeFit::kInscribed);
    const auto outer = PolyhedralConeEdges(cone, k, ConeFit::kCircumscribed);
    ASSERT_EQ(inner.size(), static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
      // Inscribed edges lie on the circular cone; circumscribed ones outside it, with the
      // midpoint of each face on it (tangent).
      const double angle_in = std::acos(inner[i].dot(cone.axis));
      EXPECT_NEAR(angle_in, cone.half_angle, 1e-12);
      EXPECT_FALSE(InCircularCone(cone, outer[i], 0));
      const Eigen::Vector3d face_mid = outer[i] / outer[i].dot(cone.axis) +
                                       outer[(i + 1) % k] / outer[(i + 1) % k].dot(cone.axis);
      EXPECT_NEAR(std::acos(face_mid.normalized().dot(cone.axis)), cone.half_angle, 1e-12);
    }
  }
}

TEST(FrictionCone, WrenchGeneratorsAreMomentsAboutO) {
  const FrictionCone cone = MakeFrictionCone(Contact({-1, 0, 0}, false), 0.3, 0);
  const Eigen::Vector3d O(0, 0.01, 0);
  const auto edges = PlanarConeEdges(cone);
  const auto wrenches = WrenchConeGenerators(cone, edges, O);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Eigen::Vector3d r = cone.apex - O;
    EXPECT_NEAR(wrenches[i].moment.z(), r.x() * edges[i].y() - r.y() * edges[i].x(), kTol);
    EXPECT_EQ(wrenches[i].force, edges[i]);
  }
}

}  // namespace
}  // namespace finemotion::contact
