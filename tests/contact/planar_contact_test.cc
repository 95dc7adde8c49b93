// Planar analytic contact: closed-form poses, the two-point configuration of the paper's
// Fig. 4 built independently, and a brute-force second implementation (point-to-polyline
// distances) over random near-contact poses.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/analytic_contact.h"
#include "contact/contact_state.h"
#include "geometry/pose.h"

namespace finemotion::contact {
namespace {

using Eigen::Vector2d;
using geometry::Pose2;
using geometry::ToIsometry;

constexpr double kDeg = std::numbers::pi / 180.0;
// The acceptance bar for contact points; closed forms at 1e-2 m scale reach ~1e-17.
constexpr double kPointTol = 1e-9;
constexpr double kRoundoff = 1e-15;  // a few ulps of centimetre coordinates

geometry::Peg Peg(double r = 10e-3, double L = 60e-3) {
  return {geometry::PegShape::kRectangle, r, L, 0.2};
}
geometry::Hole Slot(double R = 10.02e-3, double depth = 30e-3, double chamfer = 0,
                    double angle = 45 * kDeg) {
  return {geometry::HoleShape::kSlot, R, depth, chamfer, angle};
}

const ContactPoint* Find(const std::vector<ContactPoint>& contacts, const std::string& peg,
                         const std::string& hole) {
  for (const ContactPoint& c : contacts) {
    if (c.peg_feature == peg && c.hole_feature == hole) return &c;
  }
  return nullptr;
}

TEST(SlotContact, FarAwayHasNoContact) {
  const auto contacts = FindSlotContacts(Peg(), Slot(), ToIsometry(Pose2{0, 5e-3, 0}), 1e-9);
  EXPECT_TRUE(contacts.empty());
  EXPECT_EQ(ClassifyContacts(contacts, 2).state, ContactState::kNone);
}

TEST(SlotContact, UprightPegAgainstTheRightWall) {
  const double R = 10.02e-3, r = 10e-3;
  const double dx = R - r - 1e-6;  // 1 µm from the wall
  const auto contacts = FindSlotContacts(Peg(), Slot(R), ToIsometry(Pose2{dx, -10e-3, 0}), 2e-6);
  const ContactPoint* wall = Find(contacts, "peg.corner.bottom_right", "hole.wall.right");
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(wall->gap, 1e-6, kRoundoff);
  EXPECT_NEAR(wall->p_HC.x(), R, kRoundoff);
  EXPECT_NEAR(wall->p_HC.y(), -10e-3, kRoundoff);
  EXPECT_NEAR(wall->nhat_H.x(), -1.0, kRoundoff);
  EXPECT_FALSE(wall->normal_on_peg);
  // The mouth edge touches the same side: a line contact.
  const ContactPoint* edge = Find(contacts, "peg.side.right", "hole.edge.mouth.right");
  ASSERT_NE(edge, nullptr);
  EXPECT_NEAR(edge->gap, 1e-6, kRoundoff);
  EXPECT_TRUE(edge->normal_on_peg);
  EXPECT_EQ(ClassifyContacts(contacts, 2, 1e-9).state, ContactState::kLine);
}

// The two-point configuration: tilted counter-clockwise by theta with its bottom centre at
// depth l, the peg's bottom-right corner on the right wall and its left side on the left
// mouth edge K. For given r, theta and l the slot that makes this exact has
// 2R = l tan(theta) + r (cos(theta) + sec(theta)).
struct TwoPoint {
  double r, R, theta, l;
  Pose2 pose;
  Vector2d corner;  // the bottom-right corner, on x = R
  Vector2d K;       // (-R, 0)
};

TwoPoint MakeTwoPoint(double r, double theta, double l) {
  TwoPoint t{
      r, (l * std::tan(theta) + r * (std::cos(theta) + 1 / std::cos(theta))) / 2, theta, l, {}, {},
      {}};
  t.pose = Pose2{t.R - r * std::cos(theta), -l, theta};
  t.corner = Vector2d(t.R, -l + r * std::sin(theta));
  t.K = Vector2d(-t.R, 0);
  return t;
}

TEST(SlotContact, TiltedPegInTwoPointContactAsANewUserWouldTryIt) {
  const TwoPoint t = MakeTwoPoint(10e-3, 1 * kDeg, 5e-3);
  const auto contacts = FindSlotContacts(Peg(t.r), Slot(t.R), ToIsometry(t.pose), kDefaultMargin);
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(ClassifyContacts(contacts, 2).state, ContactState::kTwoPoint);
  const ContactPoint* wall = Find(contacts, "peg.corner.bottom_right", "hole.wall.right");
  const ContactPoint* edge = Find(contacts, "peg.side.left", "hole.edge.mouth.left");
  ASSERT_NE(wall, nullptr);
  ASSERT_NE(edge, nullptr);
  EXPECT_NEAR((wall->p_HC.head<2>() - t.corner).norm(), 0, kPointTol);
  EXPECT_NEAR((edge->p_HC.head<2>() - t.K).norm(), 0, kPointTol);
  EXPECT_NEAR(wall->gap, 0, kPointTol);
  EXPECT_NEAR(edge->gap, 0, kPointTol);
  // The right wall pushes the peg toward -x; the mouth edge pushes along the left side's
  // inward normal (cos(theta), sin(theta)).
  EXPECT_NEAR((wall->nhat_H.head<2>() - Vector2d(-1, 0)).norm(), 0, kRoundoff);
  EXPECT_NEAR((edge->nhat_H.head<2>() - Vector2d(std::cos(t.theta), std::sin(t.theta))).norm(), 0,
              kRoundoff);
  EXPECT_TRUE(edge->normal_on_peg);
  EXPECT_FALSE(wall->normal_on_peg);
}

TEST(SlotContact, PenetrationIsReportedOnceWithItsDepth) {
  // The bottom-right corner 1 µm into the right wall, near the mouth: the wall, not the top
  // surface (which the corner is 10 mm below), is the contact.
  const double R = 10.02e-3, r = 10e-3;
  const auto contacts =
      FindSlotContacts(Peg(), Slot(R), ToIsometry(Pose2{R - r + 1e-6, -10e-3, 0}), 1e-9);
  const ContactPoint* wall = Find(contacts, "peg.corner.bottom_right", "hole.wall.right");
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(wall->gap, -1e-6, kRoundoff);
  EXPECT_EQ(Find(contacts, "peg.corner.bottom_right", "hole.top.right"), nullptr);
}

TEST(SlotContact, FlatOnTheBottomIsALine) {
  const auto contacts = FindSlotContacts(Peg(), Slot(), ToIsometry(Pose2{0, -30e-3, 0}), 1e-9);
  EXPECT_NE(Find(contacts, "peg.corner.bottom_left", "hole.bottom"), nullptr);
  EXPECT_NE(Find(contacts, "peg.corner.bottom_right", "hole.bottom"), nullptr);
  EXPECT_EQ(ClassifyContacts(contacts, 2).state, ContactState::kLine);
}

TEST(SlotContact, RestingOnTheTopSurfaceBesideTheHole) {
  const auto contacts = FindSlotContacts(Peg(), Slot(), ToIsometry(Pose2{40e-3, 0, 0}), 1e-9);
  EXPECT_EQ(contacts.size(), 2u);
  EXPECT_EQ(ClassifyContacts(contacts, 2).state, ContactState::kLine);
  for (const ContactPoint& c : contacts) EXPECT_EQ(c.hole_feature, "hole.top.right");
}

TEST(SlotContact, CornerOnTheChamferFace) {
  const double R = 10.02e-3, w = 1e-3, alpha = 30 * kDeg;
  const geometry::Hole hole = Slot(R, 30e-3, w, alpha);
  // A point halfway down the right chamfer face, and the peg's bottom-left corner on it.
  const Vector2d mid(R + w / 2, -w * std::tan(alpha) / 2);
  const double r = 10e-3;
  const auto contacts =
      FindSlotContacts(Peg(r), hole, ToIsometry(Pose2{mid.x() + r, mid.y(), 0}), 1e-9);
  const ContactPoint* c = Find(contacts, "peg.corner.bottom_left", "hole.chamfer.right");
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR(c->gap, 0, kRoundoff);
  // The right chamfer face rises to the right: its free-space normal is (-sin, cos).
  EXPECT_NEAR((c->nhat_H.head<2>() - Vector2d(-std::sin(alpha), std::cos(alpha))).norm(), 0,
              kRoundoff);
}

TEST(PlateContact, FlatAndTilted) {
  const geometry::Plate plate{40e-3, 10e-3};
  const auto flat = FindPlanarPlateContacts(Peg(), plate, ToIsometry(Pose2{5e-3, 0, 0}), 1e-9);
  EXPECT_EQ(ClassifyContacts(flat, 2).state, ContactState::kLine);
  // Tilted by 1 deg with the low (bottom-left) corner on the plate.
  const double theta = 1 * kDeg, r = 10e-3;
  const auto tilted =
      FindPlanarPlateContacts(Peg(), plate, ToIsometry(Pose2{0, r * std::sin(theta), theta}), 1e-9);
  ASSERT_EQ(tilted.size(), 1u);
  EXPECT_EQ(tilted[0].peg_feature, "peg.corner.bottom_left");
  EXPECT_EQ(tilted[0].hole_feature, "base.top");
  EXPECT_NEAR(tilted[0].gap, 0, kRoundoff);
}

// A second implementation for the peg corners: the distance from a point in free space to the
// hole's boundary polyline, by brute force over its segments.
double DistanceToSlotBoundary(const Vector2d& q, const geometry::Hole& hole) {
  const double R = hole.radius, D = hole.depth, far = 1.0;
  const std::vector<Vector2d> polyline = {{-far, 0}, {-R, 0}, {-R, -D}, {R, -D}, {R, 0}, {far, 0}};
  double best = 1e9;
  for (std::size_t k = 0; k + 1 < polyline.size(); ++k) {
    const Vector2d a = polyline[k], d = polyline[k + 1] - a;
    const double t = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * d - q).norm());
  }
  return best;
}

TEST(SlotContact, CornerGapsMatchBruteForceDistances) {
  std::mt19937_64 rng(42);
  const double r = 10e-3, R = 10.005e-3, margin = 5e-6;
  const geometry::Hole hole = Slot(R);
  std::uniform_real_distribution<double> theta(-0.3 * kDeg, 0.3 * kDeg), depth(0.5e-3, 29e-3),
      jitter(-4e-6, 8e-6);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // Put the bottom-right corner near the right wall, then jitter the pose.
    const double th = theta(rng);
    const Pose2 pose{R - r * std::cos(th) - jitter(rng), -depth(rng), th};
    const auto contacts = FindSlotContacts(Peg(r, 60e-3), hole, ToIsometry(pose), margin);
    const Eigen::Isometry3d X = ToIsometry(pose);
    for (const auto& [name, corner] :
         {std::pair<std::string, Vector2d>{"peg.corner.bottom_left", Vector2d(-r, 0)},
          {"peg.corner.bottom_right", Vector2d(r, 0)}}) {
      const Vector2d q = (X * Eigen::Vector3d(corner.x(), corner.y(), 0)).head<2>();
      if (std::abs(q.x()) >= R) continue;  // inside the wall: penetration, checked elsewhere
      const double expected = DistanceToSlotBoundary(q, hole);
      double reported = 1e9;
      for (const ContactPoint& c : contacts) {
        if (c.peg_feature == name) reported = std::min(reported, c.gap);
      }
      if (expected < margin) {
        ASSERT_NEAR(reported, expected, kRoundoff) << name << " trial " << trial;
        ++checked;
      } else {
        ASSERT_EQ(reported, 1e9) << name << " reported beyond the margin, trial " << trial;
      }
    }
    // Every reported witness point lies on the peg's boundary and every point on the slot's.
    for (const ContactPoint& c : contacts) {
      ASSERT_NEAR(c.nhat_H.norm(), 1.0, kRoundoff);
      const Eigen::Vector3d witness_P = X.inverse() * (c.p_HC + c.gap * c.nhat_H);
      const double to_peg_boundary =
          std::min({std::abs(witness_P.x() - r), std::abs(witness_P.x() + r),
                    std::abs(witness_P.y()), std::abs(witness_P.y() - 60e-3)});
      ASSERT_LT(to_peg_boundary, kRoundoff * 10);
    }
  }
  EXPECT_GT(checked, 500);  // the poses did reach the margin often
}

}  // namespace
}  // namespace finemotion::contact
