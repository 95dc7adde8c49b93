// Rotation zones against the physics they promise: for random two-point configurations,
// every reaction in the cones turns the peg the zone's way about every point inside the zone
// (sound), and just outside, some reaction in the cones turns it the other way (tight).

#include "contact/rotation_zone.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/analytic_contact.h"
#include "geometry/pose.h"
#include "tests/support/sample_scale.h"

namespace finemotion::contact {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Config {
  std::vector<ContactPoint> contacts;
  double mu = 0;
  double theta_u = 0;
  double R = 0;
};

// The two-point configuration of the paper's Fig. 4, exact by construction: a peg tilted by
// theta with its bottom centre at depth l touches the right wall with its bottom-right corner
// and the left mouth edge with its left side when 2R = l tan(theta) + r (cos + sec)(theta).
Config RandomTwoPoint(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> r_of(5e-3, 15e-3), theta_of(0.2 * kDeg, 5 * kDeg),
      l_of(1e-3, 30e-3), mu_of(0.05, 0.8), theta_u_of(0, 2 * kDeg), side(0, 1);
  const double r = r_of(rng), l = l_of(rng);
  const double theta = theta_of(rng) * (side(rng) < 0.5 ? 1 : -1);
  const double R =
      (l * std::tan(std::abs(theta)) + r * (std::cos(theta) + 1 / std::cos(theta))) / 2;
  const double x = theta > 0 ? R - r * std::cos(theta) : -(R - r * std::cos(theta));
  const geometry::Peg peg{geometry::PegShape::kRectangle, r, l + 20e-3, 0.1};
  const geometry::Hole hole{geometry::HoleShape::kSlot, R, l + 10e-3, 0, 0.7};
  Config c;
  c.contacts =
      FindSlotContacts(peg, hole, geometry::ToIsometry(geometry::Pose2{x, -l, theta}), 1e-12);
  c.mu = mu_of(rng);
  c.theta_u = theta_u_of(rng);
  c.R = R;
  return c;
}

// A point strictly inside a convex polygon or polyhedron: positive random weights on its
// vertices.
template <typename Vector>
Vector RandomInside(const std::vector<Vector>& vertices, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> w(0.01, 1.0);
  Vector sum = Vector::Zero();
  double total = 0;
  for (const auto& v : vertices) {
    const double weight = w(rng);
    sum += weight * v;
    total += weight;
  }
  return sum / total;
}

// A random reaction in each (widened) cone: a non-negative, not-all-zero mix of its edges.
std::vector<Eigen::Vector3d> RandomReactions(const std::vector<FrictionCone>& cones,
                                             std::mt19937_64& rng) {
  std::uniform_real_distribution<double> w(0.0, 1.0);
  std::vector<Eigen::Vector3d> forces;
  for (const FrictionCone& cone : cones) {
    const auto edges = PlanarConeEdges(cone);
    forces.push_back(w(rng) * edges[0] + w(rng) * edges[1]);
  }
  forces[0] += 1e-3 * PlanarConeEdges(cones[0])[0];  // never all zero
  return forces;
}

TEST(RotationZones, SoundAndTightOnRandomTwoPointConfigurations) {
  std::mt19937_64 rng(20261213);
  int zones_tested = 0;
  for (int trial = 0; trial < test_support::Samples(1000); ++trial) {
    const Config config = RandomTwoPoint(rng);
    ASSERT_EQ(config.contacts.size(), 2u) << "trial " << trial;
    const double B = 4 * config.R;
    const geometry::Box2 box{Eigen::Vector2d(-B, -B), Eigen::Vector2d(B, B)};
    const PlanarRotationZones zones =
        CalcPlanarRotationZones(config.contacts, config.mu, config.theta_u, box);
    std::vector<Eigen::Vector3d> points;
    for (const FrictionCone& cone : zones.cones) points.push_back(cone.apex);

    for (const RotationZone* zone : {&zones.ccw, &zones.cw}) {
      if (zone->polygon.empty) continue;
      ++zones_tested;
      const double sign = zone->sense == RotationSense::kCcw ? 1.0 : -1.0;
      for (int k = 0; k < 100; ++k) {
        const Eigen::Vector2d O = RandomInside(zone->polygon.vertices, rng);
        for (int j = 0; j < 100; ++j) {
          const double m = PlanarMoment(points, RandomReactions(zones.cones, rng), O);
          ASSERT_GT(sign * m, 0) << "trial " << trial << ": wrong sense inside the zone";
        }
      }
      // Just outside each boundary half-plane, its own cone edge turns the peg the other way.
      const std::vector<Eigen::Vector2d>& v = zone->polygon.vertices;
      for (std::size_t e = 0; e < v.size(); ++e) {
        const Eigen::Vector2d mid = (v[e] + v[(e + 1) % v.size()]) / 2;
        for (std::size_t h = 0; h < zone->half_planes.size(); ++h) {
          const geometry::HalfPlane& plane = zone->half_planes[h];
          const double n = plane.normal.norm();
          if (std::abs(plane.normal.dot(mid) - plane.offset) > 1e-12 * n) continue;
          const Eigen::Vector2d outside = mid + 1e-9 * B * plane.normal / n;
          // Half-plane h belongs to contact h / 2 and its edge h % 2.
          std::vector<Eigen::Vector3d> forces(points.size(), Eigen::Vector3d::Zero());
          forces[h / 2] = PlanarConeEdges(zones.cones[h / 2])[h % 2];
          EXPECT_LE(sign * PlanarMoment(points, forces, outside), 0)
              << "trial " << trial << ": the zone is not tight";
        }
      }
    }
  }
  EXPECT_GT(zones_tested, test_support::Samples(500));
}

// The paper's Fig. 4 geometry: a peg tilted counter-clockwise by 1 deg, 20 mm deep.
std::vector<ContactPoint> Figure4Contacts(double l) {
  const double r = 10e-3, theta = 1 * kDeg;
  const double R = (l * std::tan(theta) + r * (std::cos(theta) + 1 / std::cos(theta))) / 2;
  const geometry::Peg peg{geometry::PegShape::kRectangle, r, 60e-3, 0.1};
  const geometry::Hole hole{geometry::HoleShape::kSlot, R, 40e-3, 0, 0.7};
  return FindSlotContacts(
      peg, hole, geometry::ToIsometry(geometry::Pose2{R - r * std::cos(theta), -l, theta}), 1e-12);
}

const geometry::Box2 kBox{Eigen::Vector2d(-0.05, -0.05), Eigen::Vector2d(0.05, 0.05)};

TEST(RotationZones, TiltedPegCanBeUprightedButNotTiltedFurther) {
  // Tilted counter-clockwise: the wall contact deep on the right pushes left, the mouth edge
  // on the left pushes right. Every O between the two lines of action turns the peg
  // clockwise (upright); no O guarantees counter-clockwise.
  const auto zones = CalcPlanarRotationZones(Figure4Contacts(20e-3), 0.3, 0.0, kBox);
  EXPECT_TRUE(zones.ccw.polygon.empty);
  ASSERT_FALSE(zones.cw.polygon.empty);
  EXPECT_TRUE(geometry::SatisfiesAll(zones.cw.half_planes, Eigen::Vector2d(0, -10e-3)));
}

TEST(RotationZones, WedgedPegHasNoZone) {
  // l / D = 5 mm / 20 mm < mu = 0.3: the line between the contacts lies in both cones, a
  // squeeze along it is admissible at any magnitude, and no O has a guaranteed sense.
  const auto zones = CalcPlanarRotationZones(Figure4Contacts(5e-3), 0.3, 0.0, kBox);
  EXPECT_TRUE(zones.ccw.polygon.empty);
  EXPECT_TRUE(zones.cw.polygon.empty);
  // With less friction than l/D it has one again.
  EXPECT_FALSE(CalcPlanarRotationZones(Figure4Contacts(5e-3), 0.2, 0.0, kBox).cw.polygon.empty);
}

TEST(RotationZones, WideningByOrientationUncertaintyShrinksTheZone) {
  const auto contacts = Figure4Contacts(20e-3);
  const auto sharp = CalcPlanarRotationZones(contacts, 0.3, 0.0, kBox);
  const auto wide = CalcPlanarRotationZones(contacts, 0.3, 1 * kDeg, kBox);
  // Only the mouth-edge cone (its normal is the peg side's) widens.
  EXPECT_EQ(wide.cones[0].half_angle + wide.cones[1].half_angle,
            sharp.cones[0].half_angle + sharp.cones[1].half_angle + 1 * kDeg);
  EXPECT_LT(wide.cw.polygon.area, sharp.cw.polygon.area);
}

TEST(RotationZones, OneContactGivesHalfPlaneWedgesThatAreUnbounded) {
  ContactPoint c;
  c.p_HC = Eigen::Vector3d(0.01, -0.005, 0);
  c.nhat_H = Eigen::Vector3d(-1, 0, 0);
  const auto zones = CalcPlanarRotationZones({c}, 0.3, 0.0, kBox);
  EXPECT_FALSE(zones.ccw.polygon.empty);
  EXPECT_FALSE(zones.ccw.polygon.bounded);
  // A wall pushing toward -x: a point above the contact gets a clockwise moment, one below a
  // counter-clockwise moment ((P - O) x f with P - O = (0, -d), f = (-1, 0) is -d).
  EXPECT_TRUE(geometry::SatisfiesAll(zones.cw.half_planes, Eigen::Vector2d(0.01, 0.02)));
  EXPECT_TRUE(geometry::SatisfiesAll(zones.ccw.half_planes, Eigen::Vector2d(0.01, -0.03)));
}

TEST(ForceBalanceZones, SoundOnBalancedReactionsAndLessConservative) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> w(0, 2);
  const Eigen::Vector2d push(0, -1);  // 1 N straight down the hole
  int checked = 0;
  for (int trial = 0; trial < test_support::Samples(300); ++trial) {
    const Config config = RandomTwoPoint(rng);
    const double B = 4 * config.R;
    const geometry::Box2 box{Eigen::Vector2d(-B, -B), Eigen::Vector2d(B, B)};
    const PlanarRotationZones cones_only =
        CalcPlanarRotationZones(config.contacts, config.mu, config.theta_u, box);
    const ForceBalanceZones balanced = CalcForceBalanceZones(cones_only.cones, push, box);
    if (balanced.status != BalanceStatus::kBalanced) continue;
    std::vector<Eigen::Vector3d> points;
    std::vector<Eigen::Vector2d> edges;
    for (const FrictionCone& cone : cones_only.cones) {
      points.push_back(cone.apex);
      for (const Eigen::Vector3d& e : PlanarConeEdges(cone)) edges.push_back(e.head<2>());
    }
    for (const RotationZone* zone : {&balanced.ccw, &balanced.cw}) {
      if (zone->polygon.empty) continue;
      const double sign = zone->sense == RotationSense::kCcw ? 1.0 : -1.0;
      for (int k = 0; k < 50; ++k) {
        const Eigen::Vector2d O = RandomInside(zone->polygon.vertices, rng);
        // Reactions that balance the push: pick the second contact's edge weights, solve the
        // first contact's from sum f = -push, keep them if non-negative.
        for (int j = 0; j < 50; ++j) {
          const double l2 = w(rng), l3 = w(rng);
          const Eigen::Vector2d rest = -push - l2 * edges[2] - l3 * edges[3];
          Eigen::Matrix2d E01;
          E01 << edges[0], edges[1];
          const Eigen::Vector2d l01 = E01.colPivHouseholderQr().solve(rest);
          if ((l01.array() < 0).any()) continue;
          const Eigen::Vector2d f0 = l01(0) * edges[0] + l01(1) * edges[1];
          const Eigen::Vector2d f1 = l2 * edges[2] + l3 * edges[3];
          const double m = PlanarMoment(
              points, {Eigen::Vector3d(f0.x(), f0.y(), 0), Eigen::Vector3d(f1.x(), f1.y(), 0)}, O);
          ASSERT_GT(sign * m, -1e-12) << "trial " << trial;
          ++checked;
        }
      }
    }
    // The cone-only zones guarantee the sense for every reaction, balanced or not: they lie
    // inside the force-balance zones.
    for (const auto& [strict, loose] :
         {std::pair{&cones_only.ccw, &balanced.ccw}, std::pair{&cones_only.cw, &balanced.cw}}) {
      for (const Eigen::Vector2d& v : strict->polygon.vertices) {
        for (const geometry::HalfPlane& h : loose->half_planes) {
          EXPECT_LE(h.normal.dot(v), h.offset + 1e-12 * (1 + std::abs(h.offset)));
        }
      }
    }
  }
  EXPECT_GT(checked, test_support::Samples(1000));
}

TEST(ForceBalanceZones, AWedgedPegHasNoZoneAndAnUnbalancedForceIsSaid) {
  const auto contacts = Figure4Contacts(5e-3);  // l / D < mu = 0.3: wedged
  const auto cones = CalcPlanarRotationZones(contacts, 0.3, 0, kBox).cones;
  const ForceBalanceZones wedged = CalcForceBalanceZones(cones, Eigen::Vector2d(0, -1), kBox);
  EXPECT_EQ(wedged.status, BalanceStatus::kBalanced);
  EXPECT_TRUE(wedged.ccw.polygon.empty);
  EXPECT_TRUE(wedged.cw.polygon.empty);
  // Without friction the two contacts push only sideways and slightly up: they cannot hold a
  // pull out of the hole (+y). (With friction they can: a squeeze holds it.)
  const ForceBalanceZones pulled =
      CalcForceBalanceZones(CalcPlanarRotationZones(Figure4Contacts(20e-3), 0.0, 0, kBox).cones,
                            Eigen::Vector2d(0, 1), kBox);
  EXPECT_EQ(pulled.status, BalanceStatus::kUnbalanced);
}

}  // namespace
}  // namespace finemotion::contact

namespace finemotion::contact {
namespace {

// Three contacts of a tilted cylinder in a round hole, placed directly: two on the bore wall
// (normal toward the axis) at random angles and depths, one at the mouth edge pushing into
// the peg's side (a peg normal, tilted).
std::vector<ContactPoint> RandomThreePoint(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), depth(1e-3, 25e-3),
      tilt(-3 * kDeg, 3 * kDeg);
  const double R = 10.02e-3;
  std::vector<ContactPoint> contacts;
  for (int k = 0; k < 3; ++k) {
    const double psi = angle(rng);
    ContactPoint c;
    const double z = k < 2 ? -depth(rng) : 0.0;
    c.p_HC = Eigen::Vector3d(R * std::cos(psi), R * std::sin(psi), z);
    Eigen::Vector3d n(-std::cos(psi), -std::sin(psi), 0);
    if (k == 2) n = (n + Eigen::Vector3d(0, 0, tilt(rng))).normalized();
    c.nhat_H = n;
    c.normal_on_peg = k == 2;
    contacts.push_back(c);
  }
  return contacts;
}

TEST(SpatialRotationZones, SoundAndTightOnRandomThreePointConfigurations) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> w(0, 1), mu_of(0.05, 0.6), tu_of(0, 1 * kDeg);
  const geometry::Box3 box{Eigen::Vector3d(-0.05, -0.05, -0.05), Eigen::Vector3d(0.05, 0.05, 0.05)};
  int zones_tested = 0;
  for (int trial = 0; trial < test_support::Samples(1000); ++trial) {
    const std::vector<ContactPoint> contacts = RandomThreePoint(rng);
    const Eigen::Vector3d axis =
        Eigen::Vector3d(w(rng) - 0.5, w(rng) - 0.5, 0.2 * (w(rng) - 0.5)).normalized();
    const SpatialRotationZones zones =
        CalcSpatialRotationZones(contacts, mu_of(rng), tu_of(rng), axis, box, 6);
    std::vector<Eigen::Vector3d> points;
    std::vector<std::vector<Eigen::Vector3d>> edges;
    for (const FrictionCone& cone : zones.cones) {
      points.push_back(cone.apex);
      edges.push_back(PolyhedralConeEdges(cone, zones.cone_edges, zones.fit));
    }
    for (const SpatialRotationZone* zone : {&zones.positive, &zones.negative}) {
      if (zone->polyhedron.empty) continue;
      ++zones_tested;
      const auto& v = zone->polyhedron.vertices;
      for (int k = 0; k < 100; ++k) {
        const Eigen::Vector3d O = RandomInside(v, rng);
        for (int j = 0; j < 100; ++j) {
          std::vector<Eigen::Vector3d> forces;
          for (const auto& cone_edges : edges) {
            Eigen::Vector3d f = Eigen::Vector3d::Zero();
            for (const auto& g : cone_edges) f += w(rng) * g;
            forces.push_back(f);
          }
          ASSERT_GT(zone->sign * SpatialMoment(points, forces, O, zones.axis), 0)
              << "trial " << trial;
        }
      }
      // Just outside a face, the edge that bounds it turns the other way (or not at all).
      for (const auto& face : zone->polyhedron.faces) {
        Eigen::Vector3d mid = Eigen::Vector3d::Zero();
        for (int index : face) mid += v[index];
        mid /= static_cast<double>(face.size());
        for (std::size_t h = 0; h < zone->half_spaces.size(); ++h) {
          const geometry::HalfSpace& plane = zone->half_spaces[h];
          const double n = plane.normal.norm();
          if (n == 0 || std::abs(plane.normal.dot(mid) - plane.offset) > 1e-12 * n) continue;
          const Eigen::Vector3d outside = mid + 1e-9 * plane.normal / n;
          const std::size_t contact = h / zones.cone_edges, edge = h % zones.cone_edges;
          std::vector<Eigen::Vector3d> forces(points.size(), Eigen::Vector3d::Zero());
          forces[contact] = edges[contact][edge];
          EXPECT_LE(zone->sign * SpatialMoment(points, forces, outside, zones.axis), 1e-15)
              << "trial " << trial;
        }
      }
      // The polyhedral (circumscribed) zone lies inside the exact circular-cone zone. A sliver
      // (exactly non-empty but thinner than the rounding of its vertices to doubles) has no
      // point that doubles can place inside it: skip those.
      constexpr double kSliverVolume = 1e-12 * 1e-3;  // 1e-12 of the 0.1 m box's volume
      for (int k = 0; k < 20 && zone->polyhedron.volume > kSliverVolume; ++k) {
        EXPECT_TRUE(
            InSpatialZoneCircular(zones.cones, zones.axis, RandomInside(v, rng), zone->sign));
      }
    }
  }
  EXPECT_GT(zones_tested, test_support::Samples(300));
}

}  // namespace
}  // namespace finemotion::contact
