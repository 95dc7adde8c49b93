// FindSquareHoleContacts and FindBoxPlateContacts (box peg; square hole with or without
// chamfer; disc plate) against closed forms worked by hand, against an independent brute
// force (long double distances between the tessellated parts' triangles, found by a
// different method: golden-section search along segments, barycentric clamping on
// triangles), and against FclContact on the exact square-hole meshes (fixed seeds).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/analytic_contact.h"
#include "contact/contact_state.h"
#include "contact/fcl_contact.h"
#include "contact/tessellation.h"
#include "tests/support/sample_scale.h"

namespace finemotion::contact {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using LD = long double;
using Vector3L = Eigen::Matrix<LD, 3, 1>;

constexpr double kPi = std::numbers::pi;

// Gaps against hand geometry: the model evaluates them from 1e-2 m coordinates (rounding
// ~1e-17 m); the hand formulas round the same way. 1000x tighter than the promised 1e-9 m.
constexpr double kGapTol = 1e-12;
// Contact points against hand geometry: the same rounding, on positions.
constexpr double kPointTol = 1e-12;
// Unit normals, to the rounding of a normalised 3-vector.
constexpr double kUnitTol = 1e-12;
// Brute force: gaps agree to this. The oracle is exact to long double rounding (1e-21 m) and
// its golden-section search locates a minimum to ~1e-12 of a segment, which changes a gap at
// a minimum by its square; the model rounds to ~1e-17 m.
constexpr double kBruteGapTol = 1e-12;
// Brute force: contact positions agree to the promised 1e-9 m (the oracle's search error
// along a segment, 1e-14 m, is far below).
constexpr double kBrutePointTol = 1e-9;
// An oracle minimum this close to the margin may be reported or not (rounding of each side).
constexpr double kBand = 1e-11;
// FCL on the exact square-hole meshes: its gaps are exact to rounding of clipped
// coordinates (fcl_contact_test's kExact).
constexpr double kFclGapTol = 1e-12;

// ---- parts and poses ----------------------------------------------------------------------

constexpr double kR = 10e-3;        // peg half-width
constexpr double kL = 40e-3;        // peg length
constexpr double kHole = 10.02e-3;  // bore half-width: 20 um clearance
constexpr double kDepth = 30e-3;

geometry::Peg Box(double r = kR, double L = kL) { return {geometry::PegShape::kBox, r, L, 0.1}; }
geometry::Hole SquareHole(double R = kHole, double depth = kDepth, double chamfer = 0,
                          double angle = kPi / 4) {
  return {geometry::HoleShape::kSquare, R, depth, chamfer, angle};
}
geometry::Plate Disc(double radius = 50e-3, double depth = 5e-3) { return {radius, depth}; }

// Peg at bottom centre c with rotation R_HP.
Isometry3d Pose(const Vector3d& c, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = c;
  return X;
}
Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

std::string Describe(const std::vector<ContactPoint>& contacts) {
  std::ostringstream out;
  out.precision(17);
  for (const ContactPoint& c : contacts) {
    out << "  " << c.hole_feature << " / " << c.peg_feature << " gap " << c.gap << " at ("
        << c.p_HC.transpose() << ") n (" << c.nhat_H.transpose() << ")"
        << (c.normal_on_peg ? " on peg" : "") << "\n";
  }
  return out.str();
}

std::vector<const ContactPoint*> Select(const std::vector<ContactPoint>& contacts,
                                        const std::string& hole, const std::string& peg) {
  std::vector<const ContactPoint*> out;
  for (const ContactPoint& c : contacts) {
    if (c.hole_feature == hole && c.peg_feature == peg) out.push_back(&c);
  }
  return out;
}

ContactState StateOf(const std::vector<ContactPoint>& contacts) {
  return ClassifyContacts(contacts, 3).state;
}

// Expects exactly one contact of the pair, at p with normal n and gap g.
void ExpectContact(const std::vector<ContactPoint>& contacts, const std::string& hole,
                   const std::string& peg, const Vector3d& p, const Vector3d& n, double g,
                   double normal_tol = kUnitTol) {
  const auto found = Select(contacts, hole, peg);
  ASSERT_EQ(found.size(), 1u) << hole << " / " << peg << "\n" << Describe(contacts);
  EXPECT_NEAR(found[0]->gap, g, kGapTol) << hole << " / " << peg;
  EXPECT_LE((found[0]->p_HC - p).norm(), kPointTol) << hole << " / " << peg << "\n"
                                                    << Describe(contacts);
  EXPECT_LE((found[0]->nhat_H - n).norm(), normal_tol) << hole << " / " << peg;
}

// ---- square hole: closed forms ------------------------------------------------------------

TEST(BoxSquareHoleClosedForm, UprightCentredBoxHasNoContact) {
  const Isometry3d X = Pose(Vector3d(0, 0, -10e-3));
  EXPECT_TRUE(FindSquareHoleContacts(Box(), SquareHole(), X, 1e-9).empty());
  EXPECT_TRUE(FindSquareHoleContacts(Box(), SquareHole(), X, 19e-6).empty());
  // With a margin beyond the clearance: every bottom corner against its two walls, every
  // vertical edge against its two mouth edges, all at the clearance.
  const std::vector<ContactPoint> all = FindSquareHoleContacts(Box(), SquareHole(), X, 21e-6);
  EXPECT_EQ(all.size(), 16u) << Describe(all);
  for (const ContactPoint& c : all) EXPECT_NEAR(c.gap, kHole - kR, kGapTol);
}

TEST(BoxSquareHoleClosedForm, OffsetToTheWallIsAFaceOfFourPoints) {
  const double g = 1e-6, l = 10e-3;
  const double offset = kHole - kR - g;
  const std::vector<ContactPoint> contacts =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(Vector3d(offset, 0, -l)), 2e-6);
  ASSERT_EQ(contacts.size(), 4u) << Describe(contacts);
  const Vector3d n(-1, 0, 0);
  for (const double s : {-1.0, 1.0}) {
    const std::string y = s > 0 ? "+y" : "-y";
    ExpectContact(contacts, "hole.wall.+x", "peg.corner.bottom.+x" + y, Vector3d(kHole, s * kR, -l),
                  n, g);
    ExpectContact(contacts, "hole.edge.mouth.+x", "peg.edge.side.+x" + y,
                  Vector3d(kHole, s * kR, 0), n, g);
  }
  for (const ContactPoint& c : contacts) {
    EXPECT_EQ(c.normal_on_peg, c.hole_feature.rfind("hole.edge", 0) == 0);
  }
  EXPECT_EQ(StateOf(contacts), ContactState::kFace);
  // Pushed 0.5 um into the wall: the same four points, each 0.5 um deep (the way out is -x,
  // never through the far side).
  const std::vector<ContactPoint> deep =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(Vector3d(kHole - kR + 0.5e-6, 0, -l)), 1e-9);
  ASSERT_EQ(deep.size(), 4u) << Describe(deep);
  for (const ContactPoint& c : deep) {
    EXPECT_NEAR(c.gap, -0.5e-6, kGapTol);
    EXPECT_LE((c.nhat_H - n).norm(), kUnitTol);
  }
}

// Tilted by theta about y (top toward +x) and rolled by phi about the peg's x: the bottom
// corner -x-y is the one nearest the -x wall (the roll moves the -y corners toward -x by
// r sin(phi) sin(theta)), the +x side leans on the +x mouth edge, which stays parallel to that
// side (u = R_y x has no y component), between the two vertical edges.
TEST(BoxSquareHoleClosedForm, TiltedBoxTouchesAWallWithACornerAndTheMouthWithItsSide) {
  const double theta = 2e-3, phi = 5e-4, g1 = 0.5e-6, g2 = 0.3e-6;
  const Eigen::Matrix3d R = Ry(theta) * Rx(phi);
  const Vector3d u = R.col(0), v = R.col(1), a = R.col(2);
  // -x wall: the corner c - r u - r v has x = c_x - r cos(theta) - r sin(phi) sin(theta).
  const double cx = -kHole + g1 + kR * std::cos(theta) + kR * std::sin(phi) * std::sin(theta);
  // +x mouth edge against the +x side plane u . (p - c) = r: the gap is
  // cos(theta) (R - c_x) + sin(theta) c_z - r; choose c_z for g2.
  const double cz = (g2 + kR - std::cos(theta) * (kHole - cx)) / std::sin(theta);
  const Vector3d c(cx, 0, cz);
  // The other -x corner is 2 r sin(phi) sin(theta) = 20 nm farther: outside this margin.
  const double margin = g1 + 10e-9;
  const std::vector<ContactPoint> contacts =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(c, R), margin);
  ASSERT_EQ(contacts.size(), 3u) << Describe(contacts);
  const Vector3d corner = c - kR * u - kR * v;
  ExpectContact(contacts, "hole.wall.-x", "peg.corner.bottom.-x-y",
                Vector3d(-kHole, corner.y(), corner.z()), Vector3d::UnitX(), g1);
  // Vertical edge c + r u + s r v + t a meets the plane a0 . (p - (R, 0, 0)) = 0 through the
  // mouth line along the common normal, a0 = R_y z, a0 . a = cos(phi).
  const Vector3d a0 = Ry(theta).col(2);
  for (const double s : {-1.0, 1.0}) {
    const Vector3d p0 = c + kR * u + s * kR * v;
    const double t = -a0.dot(p0 - Vector3d(kHole, 0, 0)) / a0.dot(a);
    const double y = p0.y() + t * a.y();
    ExpectContact(contacts, "hole.edge.mouth.+x",
                  s > 0 ? "peg.edge.side.+x+y" : "peg.edge.side.+x-y", Vector3d(kHole, y, 0), -u,
                  g2);
  }
  EXPECT_EQ(StateOf(contacts), ContactState::kThreePoint);
}

// Spun about its axis by psi, the centred box jams when its corners reach the walls:
// r (cos psi + sin psi) = R. Each bottom corner touches one wall, each vertical edge at a
// corner one mouth edge.
TEST(BoxSquareHoleClosedForm, BoxSpunAboutItsAxisJamsInTheBoreCorners) {
  const double g = 0.2e-6, l = 5e-3;
  const double psi = std::asin((kHole - g) / (kR * std::sqrt(2.0))) - kPi / 4;
  const std::vector<ContactPoint> contacts =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(Vector3d(0, 0, -l), Rz(psi)), 0.5e-6);
  ASSERT_EQ(contacts.size(), 8u) << Describe(contacts);
  // The corner (+r, -r) turned by psi lies on the +x wall at y = r (sin psi - cos psi); the
  // others by the square's symmetry (a quarter turn maps wall +x to +y, corner to corner).
  const double y = kR * (std::sin(psi) - std::cos(psi));
  const std::array<std::string, 4> walls = {"+x", "+y", "-x", "-y"};
  const std::array<std::string, 4> corners = {"+x-y", "+x+y", "-x+y", "-x-y"};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d turn = Rz(k * kPi / 2);
    const Vector3d n = turn * Vector3d(-1, 0, 0);
    ExpectContact(contacts, "hole.wall." + walls[k], "peg.corner.bottom." + corners[k],
                  turn * Vector3d(kHole, y, -l), n, g);
    ExpectContact(contacts, "hole.edge.mouth." + walls[k], "peg.edge.side." + corners[k],
                  turn * Vector3d(kHole, y, 0), n, g);
  }
  EXPECT_EQ(StateOf(contacts), ContactState::kThreePoint);
}

TEST(BoxSquareHoleClosedForm, FlatOnTheBottomIsAFaceAndTiltedOneCorner) {
  const double h = 1e-7;
  const std::vector<ContactPoint> flat =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(Vector3d(3e-6, -4e-6, -kDepth + h)), 1e-6);
  ASSERT_EQ(flat.size(), 4u) << Describe(flat);
  for (const ContactPoint& c : flat) {
    EXPECT_EQ(c.hole_feature, "hole.bottom");
    EXPECT_NEAR(c.gap, h, kGapTol);
    EXPECT_LE((c.nhat_H - Vector3d::UnitZ()).norm(), kUnitTol);
  }
  EXPECT_EQ(StateOf(flat), ContactState::kFace);
  // Tilted about the diagonal (1, -1, 0): the corner -x-y goes lowest, by r sqrt(2) sin(tilt).
  const double tilt = 1e-3;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(tilt, Vector3d(1, -1, 0).normalized()).toRotationMatrix();
  const Vector3d c(0, 0, -kDepth + kR * std::sqrt(2.0) * std::sin(tilt) + h);
  const std::vector<ContactPoint> one =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(c, R), 1e-6);
  ASSERT_EQ(one.size(), 1u) << Describe(one);
  const Vector3d corner = c + R * Vector3d(-kR, -kR, 0);
  ExpectContact(one, "hole.bottom", "peg.corner.bottom.-x-y",
                Vector3d(corner.x(), corner.y(), -kDepth), Vector3d::UnitZ(), corner.z() + kDepth);
  EXPECT_NEAR(one[0].gap, h, 1e-15);  // the rotation's own rounding on 1e-2 m
}

TEST(BoxSquareHoleChamfer, OffsetUprightBoxRestsOnTheChamferWithItsBottomEdge) {
  const double w = 1e-3, alpha = kPi / 4;
  const geometry::Hole hole = SquareHole(kHole, kDepth, w, alpha);
  const double sa = std::sin(alpha), ca = std::cos(alpha), drop = w * std::tan(alpha);
  // The +x bottom edge at x = c_x + r, height z over the +x chamfer: gap ca (z + drop) -
  // sa (x - R). Put the edge 0.4 mm into the chamfer's width, 0.1 um above it.
  const double g = 1e-7, x = kHole + 0.4e-3;
  const double z = (g + sa * (x - kHole)) / ca - drop;
  const Vector3d c(x - kR, 0, z);
  const std::vector<ContactPoint> contacts = FindSquareHoleContacts(Box(), hole, Pose(c), 1e-6);
  ASSERT_EQ(contacts.size(), 2u) << Describe(contacts);
  const Vector3d n(-sa, 0, ca);
  for (const double s : {-1.0, 1.0}) {
    const Vector3d corner(x, s * kR, z);
    ExpectContact(contacts, "hole.chamfer.+x",
                  s > 0 ? "peg.corner.bottom.+x+y" : "peg.corner.bottom.+x-y", corner - g * n, n,
                  g);
  }
  EXPECT_EQ(StateOf(contacts), ContactState::kLine);
}

// Tilted by theta about y with its top toward -x, the bottom face over the +x chamfer edge
// (T, y, 0), parallel to it: a line contact whose ends are the crossings of the bottom edges
// +-y. The face drops toward -x by tan(theta), the chamfer faster (tan(alpha)): clear of both.
TEST(BoxSquareHoleChamfer, TiltedBottomFaceRestsOnTheChamferEdge) {
  const double w = 1e-3, alpha = kPi / 4;
  const geometry::Hole hole = SquareHole(kHole, kDepth, w, alpha);
  const double T = kHole + w, theta = 0.1, g = 0.2e-6;
  const Eigen::Matrix3d R = Ry(-theta);
  const Vector3d a = R.col(2);
  // The bottom plane a . (p - c) = 0: the edge point (T, y, 0) is g above it for
  // -sin(theta)... a = (-sin(theta), 0, cos(theta)): a . ((T, y, 0) - c) = -g.
  const double cx = T - 0.5 * kR;
  const double cz = (g - std::sin(theta) * (T - cx)) / std::cos(theta);
  const Vector3d c(cx, 0, cz);
  const std::vector<ContactPoint> contacts = FindSquareHoleContacts(Box(), hole, Pose(c, R), 1e-6);
  ASSERT_EQ(contacts.size(), 2u) << Describe(contacts);
  // The crossing of the bottom edge c + s r v + t u (v = y) with the edge line: y = s r.
  for (const double s : {-1.0, 1.0}) {
    ExpectContact(contacts, "hole.edge.chamfer.+x",
                  s > 0 ? "peg.edge.bottom.+y" : "peg.edge.bottom.-y", Vector3d(T, s * kR, 0), a,
                  g);
  }
  EXPECT_EQ(StateOf(contacts), ContactState::kLine);
}

TEST(BoxSquareHoleDegenerate, BoxOnTheTopOverACornerIsAFace) {
  // Level, 0.1 um above the top, its centre over the mouth corner (+R, +R): three of its
  // corners over the top surface, and its bottom edges cross the two mouth edges.
  const double h = 1e-7;
  const Vector3d c(kHole + 1e-3, kHole + 2e-3, h);
  const std::vector<ContactPoint> contacts =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(c), 1e-6);
  EXPECT_EQ(Select(contacts, "hole.top", "peg.corner.bottom.+x+y").size(), 1u);
  EXPECT_EQ(Select(contacts, "hole.top", "peg.corner.bottom.+x-y").size(), 1u);
  EXPECT_EQ(Select(contacts, "hole.top", "peg.corner.bottom.-x+y").size(), 1u);
  EXPECT_TRUE(Select(contacts, "hole.top", "peg.corner.bottom.-x-y").empty());
  ExpectContact(contacts, "hole.edge.mouth.+x", "peg.edge.bottom.-y",
                Vector3d(kHole, c.y() - kR, 0), Vector3d::UnitZ(), h);
  ExpectContact(contacts, "hole.edge.mouth.+y", "peg.edge.bottom.-x",
                Vector3d(c.x() - kR, kHole, 0), Vector3d::UnitZ(), h);
  for (const ContactPoint& c2 : contacts) EXPECT_NEAR(c2.gap, h, kGapTol);
  EXPECT_EQ(contacts.size(), 5u) << Describe(contacts);
  EXPECT_EQ(StateOf(contacts), ContactState::kFace);
}

TEST(BoxSquareHoleDegenerate, BottomEdgeAlongTheMouthEdgeIsALine) {
  // Tilted about y (top toward +x) so the +x bottom edge is the lowest, that edge lying just
  // over the +x mouth edge: parallel edges, reported at the ends of their overlap; the body
  // leans out over the top surface, the -x bottom edge hangs inside the bore.
  const double theta = 0.1, g = 1e-7;
  const Eigen::Matrix3d R = Ry(theta);
  const Vector3d u = R.col(0);
  const Vector3d c = Vector3d(kHole, 0, g) - kR * u;  // the edge is c + r u + s v
  const std::vector<ContactPoint> contacts =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(c, R), 1e-6);
  const auto found = Select(contacts, "hole.edge.mouth.+x", "peg.edge.bottom.+x");
  ASSERT_EQ(found.size(), 2u) << Describe(contacts);
  for (const ContactPoint* f : found) {
    EXPECT_NEAR(f->gap, g, kGapTol);
    EXPECT_NEAR(std::abs(f->p_HC.y()), kR, kPointTol);
    EXPECT_LE((f->nhat_H - Vector3d::UnitZ()).norm(), kUnitTol);
  }
  // Its two vertices are over the mouth edge too, against the top's boundary; nothing else.
  EXPECT_EQ(Select(contacts, "hole.top", "peg.corner.bottom.+x+y").size(), 1u);
  EXPECT_EQ(Select(contacts, "hole.top", "peg.corner.bottom.+x-y").size(), 1u);
  EXPECT_EQ(contacts.size(), 4u) << Describe(contacts);
  EXPECT_EQ(StateOf(contacts), ContactState::kLine);
}

TEST(BoxSquareHoleDegenerate, PenetrationIsTheNearestWayOutAndFinite) {
  // The bottom corner +x+y (the lowest: tilted about (-1, 1, 0)) at (R + 3 um, y, -depth - 1
  // um), under the concave bottom edge: its way out is the edge point (R, y, -depth), depth
  // sqrt(10) um. The corner +x-y is 3 um into the wall. The box spans y in [y - 2r, y].
  const double tilt = 1e-3;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(tilt, Vector3d(-1, 1, 0).normalized()).toRotationMatrix();
  // Corner +x+y lowest.
  const Vector3d corner_P(kR, kR, 0);
  const Vector3d target(kHole + 3e-6, 10e-3, -kDepth - 1e-6);
  const Vector3d c = target - R * corner_P;
  const std::vector<ContactPoint> contacts =
      FindSquareHoleContacts(Box(), SquareHole(), Pose(c, R), 1e-9);
  const auto found = [&] {
    std::vector<const ContactPoint*> out;
    for (const ContactPoint& x : contacts) {
      if (x.peg_feature == "peg.corner.bottom.+x+y") out.push_back(&x);
    }
    return out;
  }();
  ASSERT_EQ(found.size(), 1u) << Describe(contacts);
  EXPECT_NEAR(found[0]->gap, -std::sqrt(10.0) * 1e-6, 1e-15);
  EXPECT_LE((found[0]->p_HC - Vector3d(kHole, target.y(), -kDepth)).norm(), 1e-15);
  for (const ContactPoint& x : contacts) {
    EXPECT_TRUE(x.p_HC.allFinite() && x.nhat_H.allFinite() && std::isfinite(x.gap));
    EXPECT_GT(x.gap, -10e-6) << "far side reported\n" << Describe(contacts);
  }
}

TEST(BoxSquareHoleInput, RejectsOtherShapesAndBadParts) {
  const Isometry3d X = Pose(Vector3d(0, 0, -1e-3));
  geometry::Peg cylinder = Box();
  cylinder.shape = geometry::PegShape::kCylinder;
  EXPECT_THROW(FindSquareHoleContacts(cylinder, SquareHole(), X, 1e-9), std::invalid_argument);
  geometry::Hole round = SquareHole();
  round.shape = geometry::HoleShape::kRound;
  EXPECT_THROW(FindSquareHoleContacts(Box(), round, X, 1e-9), std::invalid_argument);
  EXPECT_THROW(FindSquareHoleContacts(Box(0), SquareHole(), X, 1e-9), std::invalid_argument);
  EXPECT_THROW(FindSquareHoleContacts(Box(kR, std::nan("")), SquareHole(), X, 1e-9),
               std::invalid_argument);
  EXPECT_THROW(FindSquareHoleContacts(Box(), SquareHole(kHole, -1), X, 1e-9),
               std::invalid_argument);
  EXPECT_THROW(FindSquareHoleContacts(Box(), SquareHole(kHole, kDepth, 1e-3, 0), X, 1e-9),
               std::invalid_argument);
  EXPECT_THROW(FindSquareHoleContacts(Box(), SquareHole(kHole, 1e-3, 2e-3, kPi / 4), X, 1e-9),
               std::invalid_argument);
  EXPECT_THROW(FindBoxPlateContacts(cylinder, Disc(), X, 1e-9), std::invalid_argument);
  EXPECT_THROW(FindBoxPlateContacts(Box(), Disc(0), X, 1e-9), std::invalid_argument);
  try {
    FindSquareHoleContacts(Box(), round, X, 1e-9);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("round hole"), std::string::npos) << e.what();
  }
}

// ---- box on a disc plate: closed forms -----------------------------------------------------

TEST(BoxPlateClosedForm, FlatIsAFaceAndTiltedOneCorner) {
  const double h = 2e-7;
  const std::vector<ContactPoint> flat =
      FindBoxPlateContacts(Box(), Disc(), Pose(Vector3d(1e-3, -2e-3, h), Rz(0.3)), 1e-6);
  ASSERT_EQ(flat.size(), 4u) << Describe(flat);
  for (const ContactPoint& c : flat) {
    EXPECT_EQ(c.hole_feature, "base.top");
    EXPECT_NEAR(c.gap, h, kGapTol);
  }
  EXPECT_EQ(StateOf(flat), ContactState::kFace);
  const double tilt = 2e-3;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(tilt, Vector3d(1, -1, 0).normalized()).toRotationMatrix();
  const Vector3d c(0, 0, kR * std::sqrt(2.0) * std::sin(tilt) + h);
  const std::vector<ContactPoint> one = FindBoxPlateContacts(Box(), Disc(), Pose(c, R), 1e-6);
  ASSERT_EQ(one.size(), 1u) << Describe(one);
  const Vector3d corner = c + R * Vector3d(-kR, -kR, 0);
  ExpectContact(one, "base.top", "peg.corner.bottom.-x-y", Vector3d(corner.x(), corner.y(), 0),
                Vector3d::UnitZ(), corner.z());
}

TEST(BoxPlateClosedForm, LevelOverTheEdgeIsAFaceWithRimPoints) {
  // Centre over the rim at (Rp, 0): two corners on the top, the bottom edges +-y cross the
  // rim at x = sqrt(Rp^2 - r^2), and the arc between them lies under the face (its middle at
  // (Rp, 0, 0)).
  const double Rp = 50e-3, h = 1e-7;
  const std::vector<ContactPoint> contacts =
      FindBoxPlateContacts(Box(), Disc(Rp), Pose(Vector3d(Rp, 0, h)), 1e-6);
  EXPECT_EQ(Select(contacts, "base.top", "peg.corner.bottom.-x+y").size(), 1u);
  EXPECT_EQ(Select(contacts, "base.top", "peg.corner.bottom.-x-y").size(), 1u);
  const double xc = std::sqrt(Rp * Rp - kR * kR);
  // The rim/edge normal is the direction of a 0.1 um separation whose rim point the search
  // locates to ~1e-17 m: known to ~1e-16 / h (box_contact.cc's kPositionRounding).
  const double normal_tol = kUnitTol + 1e-16 / h;
  ExpectContact(contacts, "base.edge.top", "peg.edge.bottom.+y", Vector3d(xc, kR, 0),
                Vector3d::UnitZ(), h, normal_tol);
  ExpectContact(contacts, "base.edge.top", "peg.edge.bottom.-y", Vector3d(xc, -kR, 0),
                Vector3d::UnitZ(), h, normal_tol);
  ExpectContact(contacts, "base.edge.top", "peg.face.bottom", Vector3d(Rp, 0, 0), Vector3d::UnitZ(),
                h);
  EXPECT_EQ(contacts.size(), 5u) << Describe(contacts);
  EXPECT_EQ(StateOf(contacts), ContactState::kFace);
}

TEST(BoxPlateClosedForm, TiltedHangingOverTheEdgeTouchesTheRimWithItsFace) {
  // Tilted by theta about y (top toward +x), centre beyond the rim: the bottom face rises
  // toward -x over the disc and rests on the rim at (Rp, 0, 0). Gap: m . (e - c) with the
  // face's outward normal m = -a.
  const double Rp = 50e-3, theta = 0.2, g = 0.3e-6;
  const Eigen::Matrix3d R = Ry(theta);
  const Vector3d a = R.col(2);
  const double cx = Rp + 3e-3;
  // -a . ((Rp, 0, 0) - c) = g  ->  c_z from -sin(theta) (Rp - c_x) + cos(theta) c_z = g.
  const double cz = (g + std::sin(theta) * (Rp - cx)) / std::cos(theta);
  const std::vector<ContactPoint> contacts =
      FindBoxPlateContacts(Box(), Disc(Rp), Pose(Vector3d(cx, 0, cz), R), 1e-6);
  ASSERT_EQ(contacts.size(), 1u) << Describe(contacts);
  ExpectContact(contacts, "base.edge.top", "peg.face.bottom", Vector3d(Rp, 0, 0), a, g);
  EXPECT_TRUE(contacts[0].normal_on_peg);
  // Lower it through the rim by 0.1 um: the same contact, penetrating.
  const double cz2 = (-1e-7 + std::sin(theta) * (Rp - cx)) / std::cos(theta);
  const std::vector<ContactPoint> deep =
      FindBoxPlateContacts(Box(), Disc(Rp), Pose(Vector3d(cx, 0, cz2), R), 1e-9);
  ASSERT_EQ(deep.size(), 1u) << Describe(deep);
  EXPECT_NEAR(deep[0].gap, -1e-7, kGapTol);
}

TEST(BoxPlateClosedForm, CornerAgainstTheSide) {
  // Below the top, beside the plate: the corner -x-y 0.2 um from the side, spun by -0.3 rad so
  // that both its horizontal edges lead away from the plate.
  const double Rp = 50e-3, g = 2e-7, psi = -0.3;
  const Eigen::Matrix3d R = Rz(psi);
  const Vector3d corner_P(-kR, -kR, 0);
  const Vector3d target(Rp + g, 0, -2e-3);
  const Vector3d c = target - R * corner_P;
  const std::vector<ContactPoint> contacts =
      FindBoxPlateContacts(Box(), Disc(Rp), Pose(c, R), 1e-6);
  ASSERT_EQ(contacts.size(), 1u) << Describe(contacts);
  ExpectContact(contacts, "base.side", "peg.corner.bottom.-x-y", Vector3d(Rp, 0, -2e-3),
                Vector3d::UnitX(), g);
}

// A box through the plate (its bottom face just above, or exactly on, the plate's bottom):
// the vertices' own ways out say 0.1 um or nothing, the body is 5 mm deep (it goes out
// upwards). The backstop reports that depth (EPA, to 1e-9 m here), and moving the box by it
// along its normal (plus kMoveSlack for EPA's tolerance) separates the parts.
TEST(BoxPlateClosedForm, ThroughThePlateIsOneBodyContact) {
  constexpr double kMoveSlack = 1e-8;
  const geometry::Plate plate = Disc();
  for (const double above : {1e-7, 0.0}) {
    SCOPED_TRACE(above);
    const Isometry3d X = Pose(Vector3d(3e-3, -2e-3, -plate.depth + above));
    const std::vector<ContactPoint> contacts = FindBoxPlateContacts(Box(), plate, X, 1e-9);
    const auto body = std::find_if(contacts.begin(), contacts.end(), [](const ContactPoint& c) {
      return c.peg_feature == "peg.body" && c.hole_feature == "base.body";
    });
    ASSERT_NE(body, contacts.end()) << Describe(contacts);
    EXPECT_NEAR(body->gap, -(plate.depth - above), 1e-9);
    EXPECT_NEAR(body->nhat_H.z(), 1.0, 1e-9);
    for (const ContactPoint& c : contacts) EXPECT_LE(body->gap, c.gap);
    Isometry3d moved = X;
    moved.pretranslate((kMoveSlack - body->gap) * body->nhat_H);
    for (const ContactPoint& c : FindBoxPlateContacts(Box(), plate, moved, kMoveSlack)) {
      EXPECT_GE(c.gap, 0.0) << Describe({c});
    }
  }
}

// The feature family FclContact names: its mesh features carry no side suffixes, and it names
// the mesh vertex at a mouth corner a corner.
std::string Family(const std::string& feature) {
  const std::size_t dot = feature.rfind('.');
  const std::string tail = feature.substr(dot + 1);
  const bool suffixed = !tail.empty() && (tail[0] == '+' || tail[0] == '-');
  return suffixed ? feature.substr(0, dot) : feature;
}
// ---- brute force --------------------------------------------------------------------------

// Triangles of a mesh in H, long double.
using Triangle = std::array<Vector3L, 3>;
std::vector<Triangle> TrianglesIn(const TriangleMesh& mesh, const Isometry3d& X) {
  std::vector<Triangle> out;
  const Eigen::Matrix<LD, 3, 3> R = X.linear().cast<LD>();
  const Vector3L t = X.translation().cast<LD>();
  for (const auto& tri : mesh.triangles) {
    Triangle T;
    for (int k = 0; k < 3; ++k) T[k] = R * mesh.vertices[tri[k]].cast<LD>() + t;
    out.push_back(T);
  }
  return out;
}

// Nearest point of a triangle to q: barycentric clamping (Ericson's regions).
Vector3L NearestOnTriangle(const Triangle& T, const Vector3L& p) {
  const Vector3L &a = T[0], &b = T[1], &c = T[2];
  const Vector3L ab = b - a, ac = c - a, ap = p - a;
  const LD d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3L bp = p - b;
  const LD d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const LD vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3L cp = p - c;
  const LD d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const LD vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const LD va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const LD denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

Vector3L NearestOnSegment(const Vector3L& a, const Vector3L& b, const Vector3L& p) {
  const Vector3L e = b - a;
  const LD t = std::clamp((p - a).dot(e) / e.squaredNorm(), LD(0), LD(1));
  return a + t * e;
}

struct Pair {
  Vector3L on_hole, on_peg;
  LD distance;
};

// Closest points of two segments by golden-section search on the convex function
// s -> distance(a + s (b - a), segment cd): a different method from the model's
// closed-form common perpendicular.
Pair SegmentPair(const Vector3L& a, const Vector3L& b, const Vector3L& c, const Vector3L& d) {
  const auto f = [&](LD s) {
    const Vector3L p = a + s * (b - a);
    return (NearestOnSegment(c, d, p) - p).norm();
  };
  const LD phi = (std::sqrt(LD(5)) - 1) / 2;
  LD lo = 0, hi = 1, x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  LD f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 90; ++i) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - phi * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + phi * (hi - lo), f2 = f(x2);
    }
  }
  const Vector3L p = a + (lo + hi) / 2 * (b - a);
  return {NearestOnSegment(c, d, p), p, (NearestOnSegment(c, d, p) - p).norm()};
}

// Closest points of two disjoint triangles: among the six vertex-triangle and nine
// edge-edge pairs.
Pair TrianglePair(const Triangle& hole, const Triangle& peg) {
  Pair best{hole[0], peg[0], std::numeric_limits<LD>::infinity()};
  const auto keep = [&](const Pair& p) {
    if (p.distance < best.distance) best = p;
  };
  for (const Vector3L& v : peg) {
    const Vector3L h = NearestOnTriangle(hole, v);
    keep({h, v, (h - v).norm()});
  }
  for (const Vector3L& v : hole) {
    const Vector3L p = NearestOnTriangle(peg, v);
    keep({v, p, (p - v).norm()});
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Pair s = SegmentPair(peg[i], peg[(i + 1) % 3], hole[j], hole[(j + 1) % 3]);
      keep({s.on_hole, s.on_peg, s.distance});
    }
  }
  return best;
}

LD DistanceToMesh(const std::vector<Triangle>& mesh, const Vector3L& p) {
  LD d = std::numeric_limits<LD>::infinity();
  for (const Triangle& T : mesh) d = std::min(d, (NearestOnTriangle(T, p) - p).norm());
  return d;
}

// Whether moving x within any triangle of `mesh` that contains it changes its distance to the
// other point, along d (unit, from x toward the other point: sign +1 if x is on the hole part,
// -1 on the peg), to first order by no less than -kStationary: the pair is stationary, a
// necessary condition that distances alone check only to second order on near-flat contacts.
// The oracle's points are exact to ~1e-14 m on micrometre gaps: directions to ~1e-8.
constexpr double kStationary = 1e-7;
bool Stationary(const std::vector<Triangle>& mesh, const Vector3L& x, const Vector3L& d, LD sign) {
  for (const Triangle& T : mesh) {
    if ((NearestOnTriangle(T, x) - x).norm() > LD(1e-13)) continue;
    for (const Vector3L& v : T) {
      const Vector3L t = v - x;
      if (t.norm() <= LD(1e-13)) continue;
      // Moving x along t changes |other - x| by -sign d . t for the hole side.
      if (sign * d.dot(t) / t.norm() > LD(kStationary)) return false;
    }
  }
  return true;
}

// The oracle's contacts: pairs of points that are each other's nearest points on the other
// part's whole surface, closer than the margin, stationary, one per location. Every such pair
// is a local minimum of the distance between the parts; the model must report each.
// Distance between the axis-aligned boxes of two triangles: a lower bound of theirs, so
// pairs this far apart cannot hold a contact within the margin (and cost the most).
LD BoxDistance(const Triangle& a, const Triangle& b) {
  LD d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const LD a_lo = std::min({a[0][k], a[1][k], a[2][k]}),
             a_hi = std::max({a[0][k], a[1][k], a[2][k]});
    const LD b_lo = std::min({b[0][k], b[1][k], b[2][k]}),
             b_hi = std::max({b[0][k], b[1][k], b[2][k]});
    const LD gap = std::max({a_lo - b_hi, b_lo - a_hi, LD(0)});
    d2 += gap * gap;
  }
  return std::sqrt(d2);
}

// The oracle's contacts, and in *distance the distance between the meshes if it is below the
// margin (else infinity).
std::vector<Pair> OracleContacts(const std::vector<Triangle>& hole,
                                 const std::vector<Triangle>& peg, double margin, LD* distance) {
  std::vector<Pair> out;
  *distance = std::numeric_limits<LD>::infinity();
  for (const Triangle& h : hole) {
    for (const Triangle& p : peg) {
      if (BoxDistance(h, p) >= LD(margin)) continue;
      const Pair pair = TrianglePair(h, p);
      *distance = std::min(*distance, pair.distance);
      if (!(pair.distance < margin - kBand)) continue;
      const bool mutual =
          DistanceToMesh(hole, pair.on_peg) >= pair.distance - LD(kBruteGapTol) / 10 &&
          DistanceToMesh(peg, pair.on_hole) >= pair.distance - LD(kBruteGapTol) / 10;
      if (!mutual || !(pair.distance > 0)) continue;
      const Vector3L d = (pair.on_peg - pair.on_hole) / pair.distance;
      if (!Stationary(hole, pair.on_hole, d, 1) || !Stationary(peg, pair.on_peg, d, -1)) continue;
      const bool seen = std::any_of(out.begin(), out.end(), [&](const Pair& q) {
        return (q.on_hole - pair.on_hole).norm() < LD(kBrutePointTol);
      });
      if (!seen) out.push_back(pair);
    }
  }
  return out;
}

// Near-contact poses: random tilt up to 0.1 rad toward a random direction, random spin, the
// bottom centre random in or over the hole, moved along a random direction until the smallest
// gap of the model reaches a target in [0, margin) (the poses come from the model, the
// verdict from the oracle).
template <class Find>
std::optional<Isometry3d> NearContactPose(std::mt19937& rng, const Find& find, double margin,
                                          int family) {
  std::uniform_real_distribution<double> unit(0, 1);
  // Inside the bore the box fits only nearly aligned (it jams at a spin of about
  // (R - r) / r): a quarter turn plus up to 1 mrad there; any spin over the mouth.
  const double spin = family == 0 ? kPi / 2 * std::floor(4 * unit(rng)) + 1e-3 * (2 * unit(rng) - 1)
                                  : 2 * kPi * unit(rng);
  const double dir = 2 * kPi * unit(rng);
  const double tilt = (family == 0 ? 2e-3 : 0.1) * unit(rng);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(tilt, Vector3d(std::cos(dir), std::sin(dir), 0)).toRotationMatrix() *
      Rz(spin);
  Vector3d start, step;
  if (family == 0) {  // inside the bore, pushed sideways
    start = Vector3d(0, 0, -(0.5e-3 + 20e-3 * unit(rng)));
    const double push = 2 * kPi * unit(rng);
    step = Vector3d(std::cos(push), std::sin(push), 0);
  } else {  // over the mouth, lowered
    const double rho = 14e-3 * std::sqrt(unit(rng)), at = 2 * kPi * unit(rng);
    start = Vector3d(rho * std::cos(at), rho * std::sin(at), 15e-3);
    step = Vector3d(0, 0, -1);
  }
  const double target = margin * unit(rng);
  const auto smallest = [&](double t) {
    double g = 1;
    for (const ContactPoint& c : find(Pose(start + t * step, R), 1.0)) g = std::min(g, c.gap);
    return g;
  };
  if (smallest(0) < target) return std::nullopt;
  double lo = 0, hi = 0;
  const double stride = family == 0 ? 2e-6 : 0.2e-3;
  do {
    lo = hi;
    hi += stride;
    if (hi > 40e-3) return std::nullopt;
  } while (smallest(hi) >= target);
  for (int i = 0; i < 60 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (smallest(mid) < target ? hi : lo) = mid;
  }
  if (smallest(hi) < 0) return std::nullopt;
  return Pose(start + hi * step, R);
}

// Every reported contact is a pair of points on the two surfaces at the reported gap; every
// oracle contact is reported (same point, same gap); the smallest gaps agree.
TEST(BoxSquareHoleBruteForce, RandomNearContactPosesAgreeWithTheOracle) {
  const geometry::Peg peg = Box();
  const TriangleMesh peg_mesh = TessellateBoxPeg(peg);
  constexpr int kPoses = test_support::Samples(300);
  constexpr double kMargin = 3e-6;
  std::mt19937 rng(7130);
  int compared = 0, oracle_contacts = 0, chamfered = 0;
  double max_gap_error = 0, max_point_error = 0;
  std::map<std::string, int> kinds;
  for (int i = 0; i < kPoses; ++i) {
    const bool chamfer = i % 3 == 2;
    const geometry::Hole hole =
        chamfer ? SquareHole(kHole, kDepth, 0.8e-3, kPi / 4 + 0.2) : SquareHole();
    const auto find = [&](const Isometry3d& X, double m) {
      return FindSquareHoleContacts(peg, hole, X, m);
    };
    const std::optional<Isometry3d> X = NearContactPose(rng, find, kMargin, i % 2);
    if (!X) continue;
    const std::vector<Triangle> hole_tris =
        TrianglesIn(TessellateSquareHoleBlock(hole), Isometry3d::Identity());
    const std::vector<Triangle> peg_tris = TrianglesIn(peg_mesh, *X);
    const std::vector<ContactPoint> contacts = find(*X, kMargin);
    SCOPED_TRACE("pose " + std::to_string(i) + "\n" + Describe(contacts));
    ASSERT_FALSE(contacts.empty());
    double smallest = 1;
    for (const ContactPoint& c : contacts) {
      ASSERT_GE(c.gap, 0);  // near-contact poses from outside
      smallest = std::min(smallest, c.gap);
      EXPECT_NEAR(c.nhat_H.norm(), 1, kUnitTol);
      const Vector3L p = c.p_HC.cast<LD>();
      const Vector3L w = (c.p_HC + c.gap * c.nhat_H).cast<LD>();
      EXPECT_LE(double(DistanceToMesh(hole_tris, p)), kBruteGapTol) << "point off the hole part";
      EXPECT_LE(double(DistanceToMesh(peg_tris, w)), kBruteGapTol) << "witness off the peg";
      ++kinds[Family(c.hole_feature) + " / " + c.peg_feature.substr(0, c.peg_feature.rfind('.'))];
    }
    LD distance = 0;
    const std::vector<Pair> oracle = OracleContacts(hole_tris, peg_tris, kMargin, &distance);
    LD oracle_min = 0;
    for (const Pair& o : oracle) {
      oracle_min = std::max(oracle_min, o.distance);
      const ContactPoint* best = nullptr;
      for (const ContactPoint& c : contacts) {
        if (!best ||
            (c.p_HC.cast<LD>() - o.on_hole).norm() < (best->p_HC.cast<LD>() - o.on_hole).norm()) {
          best = &c;
        }
      }
      ASSERT_NE(best, nullptr);
      const double point_error = double((best->p_HC.cast<LD>() - o.on_hole).norm());
      const double gap_error = std::abs(best->gap - double(o.distance));
      EXPECT_LE(point_error, kBrutePointTol)
          << "oracle contact missing, gap " << double(o.distance) << " hole point ("
          << o.on_hole.cast<double>().transpose() << ") peg point ("
          << o.on_peg.cast<double>().transpose() << ")";
      EXPECT_LE(gap_error, kBruteGapTol);
      max_point_error = std::max(max_point_error, point_error);
      max_gap_error = std::max(max_gap_error, gap_error);
      ++oracle_contacts;
    }
    // The smallest gap is the distance between the two meshes (disjoint here: every gap is
    // positive), the least over all triangle pairs (those within the margin).
    EXPECT_LE(double(oracle_min), kMargin);
    EXPECT_NEAR(double(distance), smallest, kBruteGapTol);
    ++compared;
    chamfered += chamfer;
    if (HasFailure()) return;
  }
  EXPECT_GE(compared, test_support::Samples(300) * 3 / 4);
  EXPECT_GE(chamfered, compared / 4);
  std::ostringstream summary;
  for (const auto& [kind, count] : kinds) summary << "  " << kind << ": " << count << "\n";
  std::printf(
      "[ oracle   ] %d poses, %d oracle contacts, max gap error %.3g m, max point error %.3g m\n%s",
      compared, oracle_contacts, max_gap_error, max_point_error, summary.str().c_str());
}

// Box on the plate: the smallest gap against an independent one, the distance between the
// two convex solids found by dense sampling (the rim against the solid box, the peg's edges
// against the solid plate) refined by golden section, in long double.
LD DistanceToSolidBox(const Isometry3d& X, double r, double L, const Vector3L& p_H) {
  const Vector3L p = X.inverse().cast<LD>() * p_H;
  const LD dx = std::max(std::abs(p.x()) - LD(r), LD(0)),
           dy = std::max(std::abs(p.y()) - LD(r), LD(0));
  const LD dz = std::max({-p.z(), p.z() - LD(L), LD(0)});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}
LD DistanceToSolidDisc(const geometry::Plate& plate, const Vector3L& p) {
  const LD rho = std::hypot(p.x(), p.y());
  const LD dr = std::max(rho - LD(plate.radius), LD(0));
  const LD dz = std::max({p.z(), -LD(plate.depth) - p.z(), LD(0)});
  return std::hypot(dr, dz);
}
template <class F>
LD MinimiseSampled(const F& f, LD lo, LD hi, int samples) {
  int best = 0;
  LD best_value = f(lo);
  for (int i = 1; i <= samples; ++i) {
    const LD v = f(lo + (hi - lo) * i / samples);
    if (v < best_value) best_value = v, best = i;
  }
  LD a = lo + (hi - lo) * std::max(best - 1, 0) / samples;
  LD b = lo + (hi - lo) * std::min(best + 1, samples) / samples;
  const LD phi = (std::sqrt(LD(5)) - 1) / 2;
  for (int i = 0; i < 100; ++i) {
    const LD x1 = b - phi * (b - a), x2 = a + phi * (b - a);
    (f(x1) <= f(x2) ? b : a) = f(x1) <= f(x2) ? x2 : x1;
  }
  return std::min(best_value, f((a + b) / 2));
}

TEST(BoxPlateBruteForce, SmallestGapAgreesWithDenseSampling) {
  const geometry::Peg peg = Box();
  const geometry::Plate plate = Disc(30e-3, 5e-3);
  constexpr int kPoses = test_support::Samples(300);
  constexpr double kMargin = 3e-6;
  // The sampled oracle: 4000 samples then golden section, on a minimum that is a smooth
  // function's: to long double rounding over the 1e-12 the model promises here.
  constexpr double kSampledTol = 1e-12;
  std::mt19937 rng(90210);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  double max_error = 0;
  std::map<std::string, int> kinds;
  for (int i = 0; i < kPoses; ++i) {
    const double tilt = (i % 4 == 0 ? 1e-3 : 0.4) * unit(rng), dir = 2 * kPi * unit(rng);
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(tilt, Vector3d(std::cos(dir), std::sin(dir), 0)).toRotationMatrix() *
        Rz(2 * kPi * unit(rng));
    // Over the plate's rim mostly, lowered.
    const double rho = plate.radius + (unit(rng) - 0.6) * 25e-3, at = 2 * kPi * unit(rng);
    const Vector3d start(rho * std::cos(at), rho * std::sin(at), 30e-3);
    const auto smallest = [&](double t) {
      double g = 1;
      for (const ContactPoint& c :
           FindBoxPlateContacts(peg, plate, Pose(start - Vector3d(0, 0, t), R), 1.0)) {
        g = std::min(g, c.gap);
      }
      return g;
    };
    const double target = kMargin * unit(rng);
    double lo = 0, hi = 0;
    bool reached = false;
    while (hi < 60e-3) {
      lo = hi;
      hi += 0.5e-3;
      if (smallest(hi) < target) {
        reached = true;
        break;
      }
    }
    if (!reached) continue;
    for (int k = 0; k < 60 && hi - lo > 1e-15; ++k) {
      const double mid = 0.5 * (lo + hi);
      (smallest(mid) < target ? hi : lo) = mid;
    }
    const Isometry3d X = Pose(start - Vector3d(0, 0, hi), R);
    const std::vector<ContactPoint> contacts = FindBoxPlateContacts(peg, plate, X, kMargin);
    if (contacts.empty() || smallest(hi) < 0) continue;
    double model_min = 1;
    for (const ContactPoint& c : contacts) {
      model_min = std::min(model_min, c.gap);
      ++kinds[c.hole_feature + " / " + c.peg_feature.substr(0, c.peg_feature.find('.', 4))];
      // Point on the plate's surface, witness on the peg's.
      EXPECT_LE(double(DistanceToSolidDisc(plate, c.p_HC.cast<LD>())), kSampledTol);
      EXPECT_LE(double(DistanceToSolidBox(X, peg.radius, peg.length,
                                          (c.p_HC + c.gap * c.nhat_H).cast<LD>())),
                kSampledTol);
    }
    // Oracle: the rim against the solid box, the peg's 12 edges against the solid plate.
    LD oracle = MinimiseSampled(
        [&](LD beta) {
          return DistanceToSolidBox(
              X, peg.radius, peg.length,
              Vector3L(LD(plate.radius) * std::cos(beta), LD(plate.radius) * std::sin(beta), 0));
        },
        0, 2 * std::numbers::pi_v<LD>, 4000);
    const TriangleMesh mesh = TessellateBoxPeg(peg);
    for (const auto& tri : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        const Vector3L a = (X * mesh.vertices[tri[k]]).cast<LD>();
        const Vector3L b = (X * mesh.vertices[tri[(k + 1) % 3]]).cast<LD>();
        oracle = std::min(
            oracle,
            MinimiseSampled([&](LD s) { return DistanceToSolidDisc(plate, a + s * (b - a)); }, 0, 1,
                            400));
      }
    }
    SCOPED_TRACE("pose " + std::to_string(i) + "\n" + Describe(contacts));
    const double error = std::abs(double(oracle) - model_min);
    EXPECT_LE(error, kSampledTol);
    max_error = std::max(max_error, error);
    ++compared;
    if (HasFailure()) return;
  }
  EXPECT_GE(compared, test_support::Samples(300) * 3 / 4);
  std::ostringstream summary;
  for (const auto& [kind, count] : kinds) summary << "  " << kind << ": " << count << "\n";
  std::printf("[ oracle   ] plate: %d poses, max smallest-gap error %.3g m\n%s", compared,
              max_error, summary.str().c_str());
}

// ---- against FclContact on the exact meshes -------------------------------------------------

bool HasAnalyticCounterpart(const ContactPoint& m) {
  static const std::set<std::string> kFamilies = {
      "hole.top",        "hole.bottom",       "hole.wall",         "hole.chamfer",
      "hole.edge.mouth", "hole.edge.chamfer", "hole.corner.mouth", "hole.corner.chamfer"};
  return kFamilies.count(m.hole_feature) > 0;
}
bool SameHoleFamily(const std::string& analytic, const std::string& fcl) {
  const std::string a = Family(analytic);
  if (a == fcl) return true;
  // A contact exactly at a mesh corner is named after the corner.
  return (a == "hole.edge.mouth" && fcl == "hole.corner.mouth") ||
         (a == "hole.edge.chamfer" && fcl == "hole.corner.chamfer");
}

// On 200 random near-contact poses (in the bore and over the mouth, with and without chamfer)
// both models report the same contacts: each contact of one with a gap below the margin has
// one in the other on the same hole feature family, with the same gap and position. Both are
// asked with the margin plus the gap tolerance, so that a contact just inside in one and just
// outside in the other is no disagreement.
TEST(BoxSquareHoleFcl, AgreesWithFclContactOnTheExactMeshes) {
  const geometry::Peg peg = Box();
  const std::array<geometry::Hole, 2> holes = {SquareHole(),
                                               SquareHole(kHole, kDepth, 0.8e-3, kPi / 4 + 0.2)};
  std::vector<FclContact> fcl;
  for (const geometry::Hole& hole : holes) {
    fcl.emplace_back(TessellateBoxPeg(peg), TessellateSquareHoleBlock(hole));
  }
  constexpr int kPoses = test_support::Samples(200);
  constexpr double kMargin = 2e-6;
  // A point of a contact's cluster may sit anywhere on a flat or nearly flat contact; on the
  // random poses here the minima are isolated, and both models locate them exactly.
  constexpr double kPositionTol = 1e-9;
  const double query = kMargin + kFclGapTol;
  std::mt19937 rng(4242);
  int compared = 0, matched = 0, outer = 0, off_surface = 0, not_stationary = 0;
  double max_gap = 0, max_point = 0;
  for (int i = 0; i < kPoses; ++i) {
    const int which = i % 3 == 2;
    const geometry::Hole& hole = holes[which];
    const auto find = [&](const Isometry3d& X, double m) {
      return FindSquareHoleContacts(peg, hole, X, m);
    };
    const std::optional<Isometry3d> X = NearContactPose(rng, find, kMargin, i % 2);
    if (!X) continue;
    const std::vector<ContactPoint> analytic = find(*X, query);
    const std::vector<ContactPoint> mesh = fcl[which].FindContacts(*X, query);
    const std::vector<Triangle> hole_tris =
        TrianglesIn(TessellateSquareHoleBlock(hole), Isometry3d::Identity());
    const std::vector<Triangle> peg_tris = TrianglesIn(TessellateBoxPeg(peg), *X);

    SCOPED_TRACE("pose " + std::to_string(i) + "\nanalytic:\n" + Describe(analytic) + "fcl:\n" +
                 Describe(mesh));
    const auto match = [&](const ContactPoint& a, const ContactPoint& m) {
      return SameHoleFamily(a.hole_feature, m.hole_feature) &&
             std::abs(a.gap - m.gap) <= kFclGapTol && (a.p_HC - m.p_HC).norm() <= kPositionTol;
    };
    for (const ContactPoint& a : analytic) {
      if (!(a.gap < kMargin)) continue;
      const auto it = std::find_if(mesh.begin(), mesh.end(),
                                   [&](const ContactPoint& m) { return match(a, m); });
      EXPECT_NE(it, mesh.end()) << "analytic contact missing from FCL: " << a.hole_feature << " / "
                                << a.peg_feature << " gap " << a.gap;
      if (it == mesh.end()) continue;
      ++matched;
      max_gap = std::max(max_gap, std::abs(a.gap - it->gap));
      max_point = std::max(max_point, (a.p_HC - it->p_HC).norm());
    }
    for (const ContactPoint& m : mesh) {
      if (!(m.gap < kMargin)) continue;
      // The meshed block is finite (the analytic top surface is not): FclContact also pairs
      // the peg with the block's outer rim ("hole.edge" far out), which has no analytic
      // counterpart.
      if (!HasAnalyticCounterpart(m)) {
        ++outer;
        continue;
      }
      // FclContact sometimes reports a point off its named face (its face regions on the
      // finite block; seen as "hole.wall" points above the mouth), or a point where a peg
      // edge crosses an internal diagonal of the top surface's triangulation on a slope: not
      // a contact by the oracle's criteria (on the surface, stationary).
      const Vector3L p = m.p_HC.cast<LD>();
      if (DistanceToMesh(hole_tris, p) > LD(kFclGapTol)) {
        ++off_surface;
        continue;
      }
      if (m.gap > 0 &&
          (!Stationary(hole_tris, p, m.nhat_H.cast<LD>(), 1) ||
           !Stationary(peg_tris, p + LD(m.gap) * m.nhat_H.cast<LD>(), m.nhat_H.cast<LD>(), -1))) {
        ++not_stationary;
        continue;
      }
      const bool hit = std::any_of(analytic.begin(), analytic.end(),
                                   [&](const ContactPoint& a) { return match(a, m); });
      EXPECT_TRUE(hit) << "FCL contact not in the analytic model: " << m.hole_feature << " / "
                       << m.peg_feature << " gap " << m.gap;
    }
    ++compared;
    if (HasFailure()) return;
  }
  EXPECT_GE(compared, test_support::Samples(200) * 3 / 4);
  std::printf(
      "[ fcl      ] %d poses, %d contacts matched, max gap difference %.3g m, max "
      "position difference %.3g m; FCL contacts skipped: %d on the block's outer rim, %d off "
      "the surface, %d not stationary\n",
      compared, matched, max_gap, max_point, outer, off_surface, not_stationary);
}

// A Task built in code (not by the loader) may pair parts that have no model together.
TEST(AnalyticContactParts, RejectsMismatchedPairings) {
  io::Task task;
  task.kind = io::TaskKind::kPegInHole;
  task.dimension = 3;
  task.peg = geometry::Peg{geometry::PegShape::kBox, 10e-3, 60e-3, 0.2};
  task.hole = geometry::Hole{geometry::HoleShape::kRound, 10.05e-3, 30e-3, 0, 0};
  EXPECT_THROW(AnalyticContact{task}, std::invalid_argument);
  task.hole->shape = geometry::HoleShape::kSquare;
  EXPECT_NO_THROW(AnalyticContact{task});
  task.base = geometry::Plate{40e-3, 10e-3};  // a hole and a plate
  EXPECT_THROW(AnalyticContact{task}, std::invalid_argument);
  task.hole.reset();
  task.kind = io::TaskKind::kStacking;
  EXPECT_NO_THROW(AnalyticContact{task});
  task.base.reset();  // neither
  EXPECT_THROW(AnalyticContact{task}, std::invalid_argument);
}

}  // namespace
}  // namespace finemotion::contact
