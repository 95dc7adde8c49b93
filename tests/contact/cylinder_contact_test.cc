// FindRoundHoleContacts (cylinder peg, round hole with or without chamfer) against closed
// forms, against the geometric properties every contact must have, and against an
// independent brute force: dense sampling of every rim point against every face patch of the
// hole and of every edge point against the solid peg, in long double, refined by golden
// section, on several hundred near-contact poses (fixed seeds).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "contact/analytic_contact.h"
#include "tests/support/sample_scale.h"

namespace finemotion::contact {
namespace {

using Eigen::Vector3d;
using LD = long double;
using Vector3L = Eigen::Matrix<LD, 3, 1>;
using Matrix3L = Eigen::Matrix<LD, 3, 3>;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

// Gap agreement with closed forms and with the brute force: 1000x tighter than the 1e-9 m
// the contract promises; both sides evaluate gaps from 1e-2 m coordinates (rounding 1e-18 m).
constexpr double kGapTol = 1e-12;
// A contact point on its surface, a witness on the peg's: the library lets a contact sit up to
// 1e-12 m past a feature boundary; everything else is rounding (1e-18 m).
constexpr double kSurfaceTol = 1e-11;
// Unit normals, to rounding of a normalised 3-vector.
constexpr double kUnitTol = 1e-12;
// Position of a contact point: the 1e-9 m the contract promises, plus the brute force's own
// uncertainty along a flat minimum (see PointTolerance).
constexpr double kPointTol = 1e-9;
// A brute-force minimum closer than this to a feature boundary or to the margin may or may
// not be reported: the library's boundary slack is 1e-12 m, and the brute force locates a
// minimum to ~1e-10 m along a flat gap function.
constexpr double kBand = 1e-10;
// The library's slack on feature boundaries (kBoundaryTolerance in cylinder_contact.cc).
constexpr double kBoundarySlack = 1e-12;
// Rounding of the brute force's long double gaps: 1e-2 m coordinates * 1.1e-19 (x10).
constexpr double kBruteNoise = 1e-20;
// An edge-against-rim normal is the direction of the separation d between the two circles:
// perpendicular to both to 1e-9 rad where the circles are apart, and to the rounding of d's
// parts (1e-2 m coordinates, ~1e-17 m) over |d| where they nearly touch.
constexpr double kPerpendicularTol = 1e-9;
constexpr double kCoordinateRounding = 1e-17;
// The cosine of the angle between two ring points, from 1e-2 m vectors of 1e-18 m rounding.
constexpr double kCosineTol = 1e-12;
// A pair whose gap varies by less than this along a turn is a face or a ring, where every
// point is a minimum: the brute force leaves such poses to the closed-form tests.
constexpr double kBruteFlat = 1e-12;
// Brute-force resolution: 20000 samples per turn separate minima 3e-4 rad apart.
constexpr int kBruteSamples = 20000;

// ---- parts and poses ---------------------------------------------------------------------

struct Parts {
  geometry::Peg peg;
  geometry::Hole hole;
};

Parts MakeParts(double r, double L, double R, double depth, double chamfer = 0,
                double chamfer_angle = kPi / 4) {
  Parts p;
  p.peg.shape = geometry::PegShape::kCylinder;
  p.peg.radius = r;
  p.peg.length = L;
  p.peg.mass = 0.1;
  p.hole.shape = geometry::HoleShape::kRound;
  p.hole.radius = R;
  p.hole.depth = depth;
  p.hole.chamfer = chamfer;
  p.hole.chamfer_angle = chamfer_angle;
  return p;
}

double Drop(const geometry::Hole& hole) {
  return hole.chamfer > 0 ? hole.chamfer * std::tan(hole.chamfer_angle) : 0.0;
}

// Peg with bottom centre c, tilted by `tilt` about the y axis (its axis (-sin, 0, cos): the top
// leans toward -x), spun by `spin` about its own axis, then the whole pose turned by `yaw`
// about the hole axis.
Eigen::Isometry3d PegPose(const Vector3d& c, double tilt, double yaw = 0, double spin = 0) {
  const Eigen::AngleAxisd Rz(yaw, Vector3d::UnitZ());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Rz * Eigen::AngleAxisd(-tilt, Vector3d::UnitY()) *
                Eigen::AngleAxisd(spin, Vector3d::UnitZ()))
                   .toRotationMatrix();
  X.translation() = Rz * c;
  return X;
}

std::string Describe(const std::vector<ContactPoint>& contacts) {
  std::ostringstream out;
  out.precision(17);
  for (const ContactPoint& c : contacts) {
    out << "  " << c.hole_feature << " / " << c.peg_feature << " gap " << c.gap << " at ("
        << c.p_HC.x() << ", " << c.p_HC.y() << ", " << c.p_HC.z() << ") n (" << c.nhat_H.x() << ", "
        << c.nhat_H.y() << ", " << c.nhat_H.z() << ")\n";
  }
  return out.str();
}

std::vector<const ContactPoint*> Select(const std::vector<ContactPoint>& contacts,
                                        const std::string& hole_feature,
                                        const std::string& peg_feature) {
  std::vector<const ContactPoint*> out;
  for (const ContactPoint& c : contacts) {
    if (c.hole_feature == hole_feature && c.peg_feature == peg_feature) out.push_back(&c);
  }
  return out;
}

// ---- geometric properties every contact must have ----------------------------------------

// Distance from the meridian point (rho, z) to the hole part's surface, long double.
LD HoleSurfaceDistance(const geometry::Hole& hole, LD rho, LD z) {
  const LD R = hole.radius, depth = hole.depth, drop = Drop(hole);
  const LD Rt = hole.radius + hole.chamfer;
  const auto segment = [&](LD ax, LD az, LD bx, LD bz) {
    const LD dx = bx - ax, dz = bz - az;
    const LD t = std::clamp(((rho - ax) * dx + (z - az) * dz) / (dx * dx + dz * dz), LD(0), LD(1));
    return std::hypot(rho - (ax + t * dx), z - (az + t * dz));
  };
  LD d = rho >= Rt ? std::abs(z) : std::hypot(rho - Rt, z);
  if (hole.chamfer > 0) d = std::min(d, segment(R, -drop, Rt, 0));
  d = std::min(d, segment(R, -depth, R, -drop));
  d = std::min(d, segment(0, -depth, R, -depth));
  return d;
}

// Checks what every contact must satisfy: finite, unit normal, point on the named hole
// feature, witness p + gap n on the named peg feature, normal the named surface's, sorted.
void CheckContactGeometry(const Parts& parts, const Eigen::Isometry3d& X_HP, double margin,
                          const std::vector<ContactPoint>& contacts) {
  const geometry::Hole& hole = parts.hole;
  const double r = parts.peg.radius, L = parts.peg.length;
  const double R = hole.radius, Rt = hole.radius + hole.chamfer, drop = Drop(hole);
  const Vector3d a = X_HP.linear().col(2);
  for (const ContactPoint& c : contacts) {
    SCOPED_TRACE(Describe({c}));
    ASSERT_TRUE(c.p_HC.allFinite() && c.nhat_H.allFinite() && std::isfinite(c.gap));
    EXPECT_NEAR(c.nhat_H.norm(), 1.0, kUnitTol);
    EXPECT_LT(c.gap, margin);
    const Vector3d& p = c.p_HC;
    const double rho = p.head<2>().norm();
    const Vector3d radial_H = rho > 0 ? Vector3d(p.x() / rho, p.y() / rho, 0) : Vector3d::UnitX();
    EXPECT_LE(HoleSurfaceDistance(hole, rho, p.z()), kSurfaceTol) << "point off the hole part";
    if (c.hole_feature == "hole.top") {
      EXPECT_NEAR(p.z(), 0.0, kSurfaceTol);
      EXPECT_GE(rho, Rt - kSurfaceTol);
    } else if (c.hole_feature == "hole.bottom") {
      EXPECT_NEAR(p.z(), -hole.depth, kSurfaceTol);
      EXPECT_LE(rho, R + kSurfaceTol);
    } else if (c.hole_feature == "hole.wall") {
      EXPECT_NEAR(rho, R, kSurfaceTol);
      EXPECT_LE(p.z(), -drop + kSurfaceTol);
      EXPECT_GE(p.z(), -hole.depth - kSurfaceTol);
    } else if (c.hole_feature == "hole.chamfer") {
      ASSERT_GT(hole.chamfer, 0);
      EXPECT_GE(rho, R - kSurfaceTol);
      EXPECT_LE(rho, Rt + kSurfaceTol);
    } else if (c.hole_feature == "hole.edge.mouth") {
      EXPECT_NEAR(rho, R, kSurfaceTol);
      EXPECT_NEAR(p.z(), -drop, kSurfaceTol);
    } else if (c.hole_feature == "hole.edge.chamfer") {
      EXPECT_NEAR(rho, Rt, kSurfaceTol);
      EXPECT_NEAR(p.z(), 0.0, kSurfaceTol);
    } else {
      ADD_FAILURE() << "unknown hole feature " << c.hole_feature;
    }
    // The normal: the hole surface's for a rim on a face, the peg's for an edge. A rim deep
    // under the bottom corner has the corner as its nearest way out: the normal points there.
    const bool on_edge = c.hole_feature.rfind("hole.edge", 0) == 0;
    EXPECT_EQ(c.normal_on_peg, on_edge);
    const bool at_corner = std::abs(rho - R) <= kSurfaceTol &&
                           std::abs(p.z() + hole.depth) <= kSurfaceTol && c.gap < 0;
    if (at_corner) {
      const Vector3d w = p + c.gap * c.nhat_H;
      EXPECT_NEAR(double(HoleSurfaceDistance(hole, w.head<2>().norm(), w.z())), -c.gap,
                  kSurfaceTol);
    } else if (!on_edge) {
      Vector3d n_face = Vector3d::UnitZ();
      if (c.hole_feature == "hole.wall") n_face = -radial_H;
      if (c.hole_feature == "hole.chamfer") {
        const double sa = std::sin(hole.chamfer_angle), ca = std::cos(hole.chamfer_angle);
        n_face = -sa * radial_H + ca * Vector3d::UnitZ();
      }
      EXPECT_LE((c.nhat_H - n_face).norm(), kUnitTol);
    }
    // The witness, in the peg frame.
    const Vector3d w_P = X_HP.inverse() * Vector3d(p + c.gap * c.nhat_H);
    const double rho_a = w_P.head<2>().norm(), h = w_P.z();
    const Vector3d radial_P =
        rho_a > 0 ? Vector3d(w_P.x() / rho_a, w_P.y() / rho_a, 0) : Vector3d::UnitX();
    if (c.peg_feature == "peg.rim.bottom" || c.peg_feature == "peg.rim.top") {
      EXPECT_NEAR(h, c.peg_feature == "peg.rim.bottom" ? 0.0 : L, kSurfaceTol);
      EXPECT_NEAR(rho_a, r, kSurfaceTol);
      if (on_edge) {
        // Edge against rim: the normal is the two circles' common perpendicular.
        const Vector3d t_edge(-p.y() / rho, p.x() / rho, 0);
        const Vector3d t_rim = X_HP.linear() * Vector3d(-radial_P.y(), radial_P.x(), 0);
        const double tol = kPerpendicularTol + kCoordinateRounding / std::abs(c.gap);
        EXPECT_LE(std::abs(c.nhat_H.dot(t_edge)), tol);
        EXPECT_LE(std::abs(c.nhat_H.dot(t_rim)), tol);
      }
    } else if (c.peg_feature == "peg.side") {
      EXPECT_NEAR(rho_a, r, kSurfaceTol);
      EXPECT_GE(h, -kSurfaceTol);
      EXPECT_LE(h, L + kSurfaceTol);
      EXPECT_LE((c.nhat_H - X_HP.linear() * -radial_P).norm(), kUnitTol) << "not inward";
    } else if (c.peg_feature == "peg.face.bottom" || c.peg_feature == "peg.face.top") {
      const bool bottom = c.peg_feature == "peg.face.bottom";
      EXPECT_NEAR(h, bottom ? 0.0 : L, kSurfaceTol);
      EXPECT_LE(rho_a, r + kSurfaceTol);
      EXPECT_LE((c.nhat_H - (bottom ? a : Vector3d(-a))).norm(), kUnitTol);
    } else {
      ADD_FAILURE() << "unknown peg feature " << c.peg_feature;
    }
  }
  // No contact twice: one found from both sides of a boundary between two peg pieces (the
  // side and a rim, say) is one contact of its hole feature.
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const bool same = contacts[i].hole_feature == contacts[j].hole_feature &&
                        (contacts[i].p_HC - contacts[j].p_HC).norm() <= kGapTol &&
                        std::abs(contacts[i].gap - contacts[j].gap) <= kGapTol;
      EXPECT_FALSE(same) << "twice:\n" << Describe({contacts[j], contacts[i]});
    }
  }
  // Sorted by hole feature, then peg feature (then position).
  for (std::size_t i = 1; i < contacts.size(); ++i) {
    const ContactPoint& x = contacts[i - 1];
    const ContactPoint& y = contacts[i];
    EXPECT_LE(std::tie(x.hole_feature, x.peg_feature), std::tie(y.hole_feature, y.peg_feature));
  }
}

std::vector<ContactPoint> FindChecked(const Parts& parts, const Eigen::Isometry3d& X_HP,
                                      double margin) {
  std::vector<ContactPoint> contacts = FindRoundHoleContacts(parts.peg, parts.hole, X_HP, margin);
  CheckContactGeometry(parts, X_HP, margin, contacts);
  return contacts;
}

// ---- closed forms ------------------------------------------------------------------------

// 10 mm peg, 20 um radial clearance, deep hole: the numbers of the task files.
const Parts kSharp = MakeParts(10e-3, 60e-3, 10.02e-3, 30e-3);

TEST(RoundHoleClosedForm, UprightPegOffsetTowardTheWall) {
  const double r = kSharp.peg.radius, R = kSharp.hole.radius;
  for (const double gap : {0.0, 1e-7, 5e-6}) {
    const double dx = R - r - gap, depth = 5e-3;
    const auto contacts = FindChecked(kSharp, PegPose(Vector3d(dx, 0, -depth), 0), 1e-5);
    SCOPED_TRACE(Describe(contacts));
    // A line contact along the side from the bottom rim up to the mouth: its two ends.
    ASSERT_EQ(contacts.size(), 2u);
    const auto wall = Select(contacts, "hole.wall", "peg.rim.bottom");
    ASSERT_EQ(wall.size(), 1u);
    EXPECT_NEAR(wall[0]->gap, R - r - dx, kGapTol);
    EXPECT_LE((wall[0]->p_HC - Vector3d(R, 0, -depth)).norm(), kPointTol);
    EXPECT_LE((wall[0]->nhat_H - Vector3d(-1, 0, 0)).norm(), kUnitTol);
    const auto edge = Select(contacts, "hole.edge.mouth", "peg.side");
    ASSERT_EQ(edge.size(), 1u);
    EXPECT_NEAR(edge[0]->gap, R - r - dx, kGapTol);
    EXPECT_LE((edge[0]->p_HC - Vector3d(R, 0, 0)).norm(), kPointTol);
    EXPECT_LE((edge[0]->nhat_H - Vector3d(-1, 0, 0)).norm(), kUnitTol);
  }
}

TEST(RoundHoleClosedForm, GapAboveTheMarginIsNotReported) {
  const double r = kSharp.peg.radius, R = kSharp.hole.radius;
  const double dx = R - r - 2e-9;  // gap 2 nm, margin 1 nm
  EXPECT_TRUE(FindChecked(kSharp, PegPose(Vector3d(dx, 0, -5e-3), 0), 1e-9).empty());
  EXPECT_EQ(FindChecked(kSharp, PegPose(Vector3d(dx, 0, -5e-3), 0), 3e-9).size(), 2u);
}

// Whitney's exact two-point geometry for a cylinder, l tan(theta) = 2R - r (cos + sec): the
// bottom rim on the +x wall at depth l, the side on the mouth edge at -x.
TEST(RoundHoleClosedForm, TiltedPegInTwoPointContact) {
  const double r = kSharp.peg.radius, R = kSharp.hole.radius;
  for (const double theta : {0.1 * kDeg, 0.2 * kDeg, 0.5 * kDeg}) {
    const double l = (2 * R - r * (std::cos(theta) + 1 / std::cos(theta))) / std::tan(theta);
    ASSERT_GT(l, 0);
    ASSERT_LT(l, kSharp.hole.depth);
    for (const double yaw : {0.0, 1.0, -2.5}) {
      const Eigen::Isometry3d X = PegPose(Vector3d(R - r * std::cos(theta), 0, -l), theta, yaw);
      const auto contacts = FindChecked(kSharp, X, 1e-9);
      SCOPED_TRACE(Describe(contacts));
      ASSERT_EQ(contacts.size(), 2u);
      const Eigen::AngleAxisd Rz(yaw, Vector3d::UnitZ());
      const auto wall = Select(contacts, "hole.wall", "peg.rim.bottom");
      ASSERT_EQ(wall.size(), 1u);
      EXPECT_NEAR(wall[0]->gap, 0.0, kGapTol);
      EXPECT_LE((wall[0]->p_HC - Rz * Vector3d(R, 0, -l + r * std::sin(theta))).norm(), kPointTol);
      EXPECT_LE((wall[0]->nhat_H - Rz * Vector3d(-1, 0, 0)).norm(), kUnitTol);
      const auto edge = Select(contacts, "hole.edge.mouth", "peg.side");
      ASSERT_EQ(edge.size(), 1u);
      EXPECT_NEAR(edge[0]->gap, 0.0, kGapTol);
      EXPECT_LE((edge[0]->p_HC - Rz * Vector3d(-R, 0, 0)).norm(), kPointTol);
      // The side's inward normal at -x: perpendicular to the axis, toward +x and up.
      EXPECT_LE((edge[0]->nhat_H - Rz * Vector3d(std::cos(theta), 0, std::sin(theta))).norm(),
                kUnitTol);
    }
  }
}

TEST(RoundHoleClosedForm, TiltedPegAgainstTheWallOnly) {
  // Bottom rim on the +x wall, the side well clear of the opposite mouth edge: one contact,
  // at the gap the offset leaves.
  const double r = kSharp.peg.radius, R = kSharp.hole.radius, theta = 0.1 * kDeg, l = 2e-3;
  for (const double gap : {0.0, 3e-7}) {
    const Vector3d c(R - gap - r * std::cos(theta), 0, -l);
    const auto contacts = FindChecked(kSharp, PegPose(c, theta), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), 1u);
    EXPECT_EQ(contacts[0].hole_feature, "hole.wall");
    EXPECT_EQ(contacts[0].peg_feature, "peg.rim.bottom");
    EXPECT_NEAR(contacts[0].gap, gap, kGapTol);
    EXPECT_LE((contacts[0].p_HC - Vector3d(R, 0, -l + r * std::sin(theta))).norm(), kPointTol);
  }
}

TEST(RoundHoleClosedForm, UprightPegOnTheBottomIsAFace) {
  // A face on a plane is reported as three rim points at 0, 120, 240 deg, all at the gap.
  const double r = kSharp.peg.radius, depth = kSharp.hole.depth;
  for (const double gap : {0.0, 2e-7, -1e-7}) {
    const Vector3d c(3e-6, -4e-6, -depth + gap);
    const auto contacts = FindChecked(kSharp, PegPose(c, 0, 0, 0.3), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    const auto face = Select(contacts, "hole.bottom", "peg.rim.bottom");
    ASSERT_EQ(face.size(), 3u);
    ASSERT_EQ(contacts.size(), 3u);
    for (const ContactPoint* p : face) {
      EXPECT_NEAR(p->gap, gap, kGapTol);
      EXPECT_NEAR((p->p_HC - Vector3d(c.x(), c.y(), -depth)).norm(), r, kPointTol);
      EXPECT_LE((p->nhat_H - Vector3d::UnitZ()).norm(), kUnitTol);
    }
    // Spread around the rim: 120 deg apart.
    const Vector3d d0 = face[0]->p_HC - Vector3d(c.x(), c.y(), -depth);
    const Vector3d d1 = face[1]->p_HC - Vector3d(c.x(), c.y(), -depth);
    EXPECT_NEAR(d0.dot(d1) / (r * r), -0.5, kCosineTol);
  }
}

TEST(RoundHoleClosedForm, AFaceIsLevelBelow1e11RadOfTilt) {
  // Tilted 1e-13 rad, the rim's height varies by 1e-15 m: a face, three points at one gap.
  // Tilted 1e-9 rad (1e-11 m): its lowest point only, at the gap the tilt leaves.
  const double r = kSharp.peg.radius, depth = kSharp.hole.depth;
  for (const double tilt : {1e-13, 1e-9}) {
    const Vector3d c(2e-6, 0, -depth + r * std::sin(tilt));
    const auto contacts = FindChecked(kSharp, PegPose(c, tilt), 1e-9);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), tilt < 1e-11 ? 3u : 1u);
    for (const ContactPoint& p : contacts) {
      EXPECT_EQ(p.hole_feature, "hole.bottom");
      EXPECT_NEAR(p.gap, 0.0, 2 * r * tilt + kGapTol);
    }
    if (tilt > 1e-11) {
      EXPECT_NEAR(contacts[0].gap, 0.0, kGapTol);
    }
  }
}

TEST(RoundHoleClosedForm, TiltedPegOnTheBottomTouchesAtItsLowestRimPoint) {
  // Tilted little enough (0.02 deg) for the side to stay clear of the mouth edge 30 mm up.
  const double r = kSharp.peg.radius, depth = kSharp.hole.depth, theta = 0.02 * kDeg;
  // The lowest rim point of a peg leaning toward -x is its -x point, r sin(theta) below c.
  const Vector3d c(5e-6, 0, -depth + r * std::sin(theta));
  const auto contacts = FindChecked(kSharp, PegPose(c, theta), 1e-9);
  SCOPED_TRACE(Describe(contacts));
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].hole_feature, "hole.bottom");
  EXPECT_EQ(contacts[0].peg_feature, "peg.rim.bottom");
  EXPECT_NEAR(contacts[0].gap, 0.0, kGapTol);
  EXPECT_LE((contacts[0].p_HC - Vector3d(c.x() - r * std::cos(theta), 0, -depth)).norm(),
            kPointTol);
}

TEST(RoundHoleClosedForm, PegOnTheTopSurfaceFarAway) {
  const double r = kSharp.peg.radius;
  // Upright: a face, three points.
  const Vector3d c(0.2, -0.1, 4e-8);
  const auto face = FindChecked(kSharp, PegPose(c, 0), 1e-7);
  SCOPED_TRACE(Describe(face));
  ASSERT_EQ(face.size(), 3u);
  for (const ContactPoint& p : face) {
    EXPECT_EQ(p.hole_feature, "hole.top");
    EXPECT_EQ(p.peg_feature, "peg.rim.bottom");
    EXPECT_NEAR(p.gap, 4e-8, kGapTol);
    EXPECT_NEAR((p.p_HC - Vector3d(c.x(), c.y(), 0)).norm(), r, kPointTol);
  }
  // Lying on its side (axis horizontal along x): a line contact, one point on each rim.
  const Eigen::Isometry3d lying = PegPose(Vector3d(0.2, 0, r), 90 * kDeg);
  const auto line = FindChecked(kSharp, lying, 1e-9);
  SCOPED_TRACE(Describe(line));
  ASSERT_EQ(line.size(), 2u);
  const auto bottom = Select(line, "hole.top", "peg.rim.bottom");
  const auto top = Select(line, "hole.top", "peg.rim.top");
  ASSERT_EQ(bottom.size(), 1u);
  ASSERT_EQ(top.size(), 1u);
  EXPECT_NEAR(bottom[0]->gap, 0.0, kGapTol);
  EXPECT_LE((bottom[0]->p_HC - Vector3d(0.2, 0, 0)).norm(), kPointTol);
  EXPECT_LE((top[0]->p_HC - Vector3d(0.2 - kSharp.peg.length, 0, 0)).norm(), kPointTol);
}

TEST(RoundHoleClosedForm, TiltedFaceOnTheMouthEdge) {
  // A face tilted by 2 deg, its normal leaning away from +x, so that of the mouth edge the
  // point (R, 0, 0) is nearest to the face's plane: the face rests there, overhanging the
  // edge by 5 um (more would dip into the top surface beyond it). The bottom face of an
  // upright peg, and the top face of one upside down.
  const Parts parts = MakeParts(5e-3, 30e-3, 10e-3, 20e-3);
  const double R = parts.hole.radius, r = parts.peg.radius, L = parts.peg.length, gap = 3e-7;
  for (const bool top : {false, true}) {
    const double tilt = top ? kPi - 2 * kDeg : -2 * kDeg;
    const Vector3d a = PegPose(Vector3d::Zero(), tilt).linear().col(2);
    const Vector3d out_normal = top ? a : Vector3d(-a);  // the face's outward normal
    const Vector3d across = (Vector3d::UnitX() - a.x() * a).normalized();  // in the face, +x
    // Edge point E = (R, 0, 0): gap outside the face, 5 um inside its rim.
    const Vector3d c =
        Vector3d(R, 0, 0) - gap * out_normal - (top ? L : 0.0) * a - (r - 5e-6) * across;
    const auto contacts = FindChecked(parts, PegPose(c, tilt), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    const auto face = Select(contacts, "hole.edge.mouth", top ? "peg.face.top" : "peg.face.bottom");
    ASSERT_EQ(face.size(), 1u);
    EXPECT_NEAR(face[0]->gap, gap, kGapTol);
    EXPECT_LE((face[0]->p_HC - Vector3d(R, 0, 0)).norm(), kPointTol);
    EXPECT_LE((face[0]->nhat_H + out_normal).norm(), kUnitTol);
    for (const ContactPoint& p : contacts) EXPECT_GT(p.gap, 0);
  }
}

// ---- degenerate poses ---------------------------------------------------------------------

void ExpectAllFinite(const std::vector<ContactPoint>& contacts) {
  for (const ContactPoint& c : contacts) {
    EXPECT_TRUE(c.p_HC.allFinite() && c.nhat_H.allFinite() && std::isfinite(c.gap))
        << Describe({c});
  }
}

TEST(RoundHoleDegenerate, CentredUprightPegIsARingOnTheWallAndTheEdge) {
  const double r = kSharp.peg.radius, R = kSharp.hole.radius;
  const auto contacts = FindChecked(kSharp, PegPose(Vector3d(0, 0, -5e-3), 0), 1e-4);
  SCOPED_TRACE(Describe(contacts));
  ExpectAllFinite(contacts);
  for (const auto& [hole, peg] :
       {std::pair<std::string, std::string>{"hole.wall", "peg.rim.bottom"},
        {"hole.edge.mouth", "peg.side"}}) {
    const auto ring = Select(contacts, hole, peg);
    ASSERT_EQ(ring.size(), 3u) << hole << " / " << peg;
    for (const ContactPoint* p : ring) {
      EXPECT_NEAR(p->gap, R - r, kGapTol);
      EXPECT_NEAR(p->p_HC.head<2>().norm(), R, kPointTol);
    }
    EXPECT_NEAR(ring[0]->p_HC.head<2>().dot(ring[1]->p_HC.head<2>()) / (R * R), -0.5, kCosineTol);
  }
  EXPECT_EQ(contacts.size(), 6u);
}

TEST(RoundHoleDegenerate, CentredTiltedPegTouchesTheWallSymmetrically) {
  // Centred on the axis and tilted about y, the bottom rim's farthest points from the axis
  // are its two ends along y (the rim's ellipse in plan view has its major axis along y).
  const double r = kSharp.peg.radius;
  const auto contacts = FindChecked(kSharp, PegPose(Vector3d(0, 0, -5e-3), 1 * kDeg), 1e-4);
  SCOPED_TRACE(Describe(contacts));
  const auto wall = Select(contacts, "hole.wall", "peg.rim.bottom");
  ASSERT_EQ(wall.size(), 2u);
  for (const ContactPoint* p : wall) {
    EXPECT_NEAR(p->gap, kSharp.hole.radius - r, kGapTol);
    EXPECT_NEAR(std::abs(p->p_HC.y()), kSharp.hole.radius, kPointTol);
  }
  EXPECT_NEAR(wall[0]->p_HC.y(), -wall[1]->p_HC.y(), kPointTol);
}

TEST(RoundHoleDegenerate, FarAwayPosesAreEmpty) {
  for (const Vector3d& c : {Vector3d(0, 0, 1.0), Vector3d(5.0, -3.0, 0.2), Vector3d(0, 0, 1e-3)}) {
    for (const double tilt : {0.0, 0.3, kPi / 2, kPi}) {
      const Eigen::Isometry3d X = PegPose(c + Vector3d(0, 0, kSharp.peg.length), tilt, 0.4);
      EXPECT_TRUE(FindChecked(kSharp, X, 1e-9).empty()) << c.transpose() << " tilt " << tilt;
    }
  }
}

TEST(RoundHoleDegenerate, PenetratingPosesGiveTheNearestWayOut) {
  const double depth = kSharp.hole.depth;
  // 1 mm through the bottom: the bottom face, 1 mm deep, three points.
  {
    const auto contacts = FindChecked(kSharp, PegPose(Vector3d(0, 0, -depth - 1e-3), 0), 1e-9);
    SCOPED_TRACE(Describe(contacts));
    const auto bottom = Select(contacts, "hole.bottom", "peg.rim.bottom");
    ASSERT_EQ(bottom.size(), 3u);
    for (const ContactPoint* p : bottom) EXPECT_NEAR(p->gap, -1e-3, kGapTol);
    for (const ContactPoint& p : contacts) EXPECT_GE(p.gap, -1e-3 - kGapTol);
  }
  // Buried in the block beside the hole, 5 mm under the top surface.
  {
    const auto contacts = FindChecked(kSharp, PegPose(Vector3d(0.05, 0, -5e-3), 0.1), 1e-9);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_FALSE(contacts.empty());
    ExpectAllFinite(contacts);
    for (const ContactPoint& p : contacts) {
      EXPECT_EQ(p.hole_feature, "hole.top");
      EXPECT_LT(p.gap, -4e-3);
    }
  }
  // Pushed sideways 0.1 mm into the wall: the wall, not the far side of the block.
  {
    const double dx = kSharp.hole.radius - kSharp.peg.radius + 1e-4;
    const auto contacts = FindChecked(kSharp, PegPose(Vector3d(dx, 0, -5e-3), 0), 1e-9);
    SCOPED_TRACE(Describe(contacts));
    const auto wall = Select(contacts, "hole.wall", "peg.rim.bottom");
    ASSERT_EQ(wall.size(), 1u);
    EXPECT_NEAR(wall[0]->gap, -1e-4, kGapTol);
    const auto edge = Select(contacts, "hole.edge.mouth", "peg.side");
    ASSERT_EQ(edge.size(), 1u);
    EXPECT_NEAR(edge[0]->gap, -1e-4, kGapTol);
  }
}

TEST(RoundHoleDegenerate, PushedIntoTheBottomCornerReportsTheCorner) {
  // Upright, 0.2 mm into the wall and 0.1 mm through the bottom: the rim's outermost point is
  // under the bottom corner, whose circle is its nearest way out of the block.
  const double r = kSharp.peg.radius, R = kSharp.hole.radius, depth = kSharp.hole.depth;
  const Vector3d c(R - r + 2e-4, 0, -depth - 1e-4);
  const auto contacts = FindChecked(kSharp, PegPose(c, 0), 1e-9);
  SCOPED_TRACE(Describe(contacts));
  const auto wall = Select(contacts, "hole.wall", "peg.rim.bottom");
  ASSERT_EQ(wall.size(), 1u);
  EXPECT_NEAR(wall[0]->gap, -std::hypot(2e-4, 1e-4), kGapTol);
  EXPECT_LE((wall[0]->p_HC - Vector3d(R, 0, -depth)).norm(), kPointTol);
  // The part of the level rim over the bottom face: its arc, 0.1 mm deep.
  const auto bottom = Select(contacts, "hole.bottom", "peg.rim.bottom");
  ASSERT_EQ(bottom.size(), 3u);
  for (const ContactPoint* p : bottom) EXPECT_NEAR(p->gap, -1e-4, kGapTol);
  const auto side = Select(contacts, "hole.edge.mouth", "peg.side");
  ASSERT_EQ(side.size(), 1u);
  EXPECT_NEAR(side[0]->gap, -2e-4, kGapTol);
}

TEST(RoundHoleDegenerate, RimExactlyOnTheMouthEdge) {
  // The bottom rim passes through the edge point (R, 0, 0): the two circles touch (gap 0), and
  // the rim rests on the mouth corner from the wall side and the top side at once.
  const double r = kSharp.peg.radius, R = kSharp.hole.radius;
  for (const double tilt : {0.0, 0.01, -0.01}) {
    const Vector3d c = Vector3d(R, 0, 0) - r * Vector3d(std::cos(tilt), 0, std::sin(tilt));
    const auto contacts = FindChecked(kSharp, PegPose(c, tilt), 1e-9);
    SCOPED_TRACE(Describe(contacts));
    ExpectAllFinite(contacts);
    ASSERT_FALSE(contacts.empty());
    for (const ContactPoint& p : contacts) {
      EXPECT_NEAR(p.gap, 0.0, kGapTol);
      EXPECT_LE((p.p_HC - Vector3d(R, 0, 0)).norm(), 1e-6);
    }
  }
}

TEST(RoundHoleDegenerate, ExoticOrientationsStayFinite) {
  const double R = kSharp.hole.radius;
  // Horizontal across the mouth, upside down in the hole, on the axis, on the edge.
  const std::vector<Eigen::Isometry3d> poses = {
      PegPose(Vector3d(0.03, 0, kSharp.peg.radius), kPi / 2),
      PegPose(Vector3d(0, 0, 0), kPi),
      PegPose(Vector3d(0, 0, -kSharp.hole.depth + 1e-3), kPi),
      PegPose(Vector3d(R, 0, 0), kPi / 2, 0.3),
      PegPose(Vector3d(0, 0, 0), 0),
      PegPose(Vector3d(1e-13, 0, -1e-3), 1e-13),
  };
  for (const Eigen::Isometry3d& X : poses) {
    const auto contacts = FindChecked(kSharp, X, 1e-3);
    ExpectAllFinite(contacts);
  }
}

// ---- chamfer -----------------------------------------------------------------------------

const Parts kChamfered = MakeParts(10e-3, 60e-3, 10.02e-3, 30e-3, 1e-3, 45 * kDeg);

TEST(RoundHoleChamfer, CentredPegRestsOnTheChamferAsARing) {
  for (const double alpha : {30 * kDeg, 45 * kDeg, 60 * kDeg}) {
    const Parts parts = MakeParts(10.5e-3, 40e-3, 10.02e-3, 30e-3, 1e-3, alpha);
    const double r = parts.peg.radius, R = parts.hole.radius, w = parts.hole.chamfer;
    const double z = (r - R - w) * std::tan(alpha);  // where the cone has radius r
    const auto contacts = FindChecked(parts, PegPose(Vector3d(0, 0, z), 0), 1e-9);
    SCOPED_TRACE(Describe(contacts));
    const auto ring = Select(contacts, "hole.chamfer", "peg.rim.bottom");
    ASSERT_EQ(ring.size(), 3u);
    ASSERT_EQ(contacts.size(), 3u);
    for (const ContactPoint* p : ring) {
      EXPECT_NEAR(p->gap, 0.0, kGapTol);
      EXPECT_NEAR(p->p_HC.head<2>().norm(), r, kPointTol);
      EXPECT_NEAR(p->p_HC.z(), z, kPointTol);
    }
  }
}

TEST(RoundHoleChamfer, OffsetPegRestsOnTheChamferAtItsFarSide) {
  const double r = kChamfered.peg.radius, R = kChamfered.hole.radius;
  const double w = kChamfered.hole.chamfer, alpha = kChamfered.hole.chamfer_angle;
  const double dx = 0.6e-3, gap = 2e-7;
  // The rim's +x point on the cone, lifted by gap along the cone's normal.
  const Vector3d foot(r + dx, 0, (r + dx - R - w) * std::tan(alpha));
  const Vector3d n(-std::sin(alpha), 0, std::cos(alpha));
  const Vector3d c = foot + gap * n - Vector3d(r, 0, 0);
  const auto contacts = FindChecked(kChamfered, PegPose(c, 0), 1e-6);
  SCOPED_TRACE(Describe(contacts));
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].hole_feature, "hole.chamfer");
  EXPECT_EQ(contacts[0].peg_feature, "peg.rim.bottom");
  EXPECT_NEAR(contacts[0].gap, gap, kGapTol);
  EXPECT_LE((contacts[0].p_HC - foot).norm(), kPointTol);
  EXPECT_LE((contacts[0].nhat_H - n).norm(), kUnitTol);
}

TEST(RoundHoleChamfer, UprightPegAgainstTheBoreEdgeBelowTheChamfer) {
  const double r = kChamfered.peg.radius, R = kChamfered.hole.radius;
  const double drop = Drop(kChamfered.hole), gap = 4e-7;
  const auto contacts =
      FindChecked(kChamfered, PegPose(Vector3d(R - r - gap, 0, -drop - 2e-3), 0), 1e-6);
  SCOPED_TRACE(Describe(contacts));
  ASSERT_EQ(contacts.size(), 2u);
  const auto edge = Select(contacts, "hole.edge.mouth", "peg.side");
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_NEAR(edge[0]->gap, gap, kGapTol);
  EXPECT_LE((edge[0]->p_HC - Vector3d(R, 0, -drop)).norm(), kPointTol);
  ASSERT_EQ(Select(contacts, "hole.wall", "peg.rim.bottom").size(), 1u);
}

TEST(RoundHoleChamfer, TiltedSideOnTheChamferEdge) {
  // A peg leaning far over (60 deg) so that its side rests on the chamfer's top edge at -x.
  const double Rt = kChamfered.hole.radius + kChamfered.hole.chamfer, theta = 60 * kDeg;
  const double gap = 1e-7, r = kChamfered.peg.radius;
  const Vector3d a(-std::sin(theta), 0, std::cos(theta));
  const Vector3d inward(std::cos(theta), 0, std::sin(theta));  // the side's inward normal at -x
  // Bottom centre: from the edge point, across the gap and the radius, then down the axis.
  const Vector3d c = Vector3d(-Rt, 0, 0) + (gap + r) * inward - 5e-3 * a;
  const auto contacts = FindChecked(kChamfered, PegPose(c, theta), 1e-6);
  SCOPED_TRACE(Describe(contacts));
  const auto edge = Select(contacts, "hole.edge.chamfer", "peg.side");
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_NEAR(edge[0]->gap, gap, kGapTol);
  EXPECT_LE((edge[0]->p_HC - Vector3d(-Rt, 0, 0)).norm(), kPointTol);
  EXPECT_LE((edge[0]->nhat_H - inward).norm(), kUnitTol);
}

// ---- input -------------------------------------------------------------------------------

TEST(RoundHoleInput, RejectsOtherShapesAndBadPoses) {
  Parts box = kSharp;
  box.peg.shape = geometry::PegShape::kBox;
  const Eigen::Isometry3d X = PegPose(Vector3d(0, 0, -1e-3), 0);
  EXPECT_THROW(FindRoundHoleContacts(box.peg, box.hole, X, 1e-9), std::invalid_argument);
  Parts flat = kSharp;
  flat.hole.depth = 0;
  EXPECT_THROW(FindRoundHoleContacts(flat.peg, flat.hole, X, 1e-9), std::invalid_argument);
  Parts steep = kSharp;
  steep.hole.chamfer = 1e-3;
  steep.hole.chamfer_angle = kPi / 2;
  EXPECT_THROW(FindRoundHoleContacts(steep.peg, steep.hole, X, 1e-9), std::invalid_argument);
  // Invariants of the contract (FM_DEMAND: std::logic_error).
  EXPECT_THROW(FindRoundHoleContacts(kSharp.peg, kSharp.hole, X, -1.0), std::logic_error);
  Eigen::Isometry3d bad = X;
  bad.translation().x() = std::nan("");
  EXPECT_THROW(FindRoundHoleContacts(kSharp.peg, kSharp.hole, bad, 1e-9), std::logic_error);
}

// ---- brute force -------------------------------------------------------------------------

// A local minimum found by the brute force: the features, gap, point on the hole part, how
// far the point may be from the library's, and whether the library must report it (it may
// omit minima within kBand of a feature boundary or of the margin).
struct BruteContact {
  std::string hole_feature;
  std::string peg_feature;
  double gap = 0;
  Vector3d p_HC = Vector3d::Zero();
  double point_tol = kPointTol;
  bool required = true;
};

enum class Face { kTop, kChamfer, kWall, kBottom };
constexpr Face kFaces[] = {Face::kTop, Face::kChamfer, Face::kWall, Face::kBottom};
const char* FaceName(Face f) {
  switch (f) {
    case Face::kTop: return "hole.top";
    case Face::kChamfer: return "hole.chamfer";
    case Face::kWall: return "hole.wall";
    case Face::kBottom: return "hole.bottom";
  }
  return "";
}

// Distance from a meridian point to one face patch of the hole (foot clamped onto the patch),
// negative when the point is behind the face with its foot inside it; `inset` is how far the
// foot is inside the patch (negative: clamped to its boundary).
struct PatchDistance {
  LD gap = 0;
  LD foot_rho = 0, foot_z = 0;
  LD inset = 0;
};

class Oracle {
 public:
  Oracle(const Parts& parts, const Eigen::Isometry3d& X_HP)
      : r_(parts.peg.radius),
        L_(parts.peg.length),
        R_(parts.hole.radius),
        depth_(parts.hole.depth),
        drop_(Drop(parts.hole)),
        Rt_(parts.hole.radius + parts.hole.chamfer),
        chamfered_(parts.hole.chamfer > 0),
        rot_(X_HP.linear().cast<LD>()),
        t_(X_HP.translation().cast<LD>()) {}

  PatchDistance Patch(Face face, LD rho, LD z) const {
    PatchDistance d;
    switch (face) {
      case Face::kTop:
        d.foot_rho = std::max(rho, Rt_), d.foot_z = 0;
        d.inset = rho - Rt_;
        d.gap = std::hypot(rho - d.foot_rho, z);
        if (z < 0 && d.inset >= 0) d.gap = -d.gap;
        break;
      case Face::kWall:
        d.foot_rho = R_, d.foot_z = std::clamp(z, -depth_, -drop_);
        d.inset = std::min(z + depth_, -drop_ - z);
        d.gap = std::hypot(rho - R_, z - d.foot_z);
        if (rho > R_ && d.inset >= 0) d.gap = -d.gap;
        break;
      case Face::kBottom:
        d.foot_rho = std::min(rho, R_), d.foot_z = -depth_;
        d.inset = R_ - rho;
        d.gap = std::hypot(rho - d.foot_rho, z + depth_);
        if (z < -depth_ && d.inset >= 0) d.gap = -d.gap;
        break;
      case Face::kChamfer: {
        // The segment from the bore edge (R, -drop) to the chamfer edge (Rt, 0).
        const LD dx = Rt_ - R_, dz = drop_, len = std::hypot(dx, dz);
        const LD s = ((rho - R_) * dx + (z + drop_) * dz) / len;  // along the face
        const LD t = std::clamp(s / len, LD(0), LD(1));
        d.foot_rho = R_ + t * dx, d.foot_z = -drop_ + t * dz;
        d.inset = std::min(s, len - s);
        d.gap = std::hypot(rho - d.foot_rho, z - d.foot_z);
        const LD side = (z + drop_) * dx - (rho - R_) * dz;  // > 0 above the face
        if (side < 0 && d.inset >= 0) d.gap = -d.gap;
        break;
      }
    }
    return d;
  }

  bool InsideHolePart(LD rho, LD z) const {
    if (!(z < 0)) return false;
    if (z < -depth_) return true;
    return rho > (z <= -drop_ ? R_ : R_ + (Rt_ - R_) * (z + drop_) / drop_);
  }

  // A penetrating contact is the nearest way out of its witness point: its gap is minus the
  // witness's distance to the other part's surface.
  bool IsNearestWayOut(const ContactPoint& c) const {
    const Vector3L w = (c.p_HC + c.gap * c.nhat_H).cast<LD>();
    if (c.normal_on_peg) {
      return std::abs(LD(c.gap) - ToPeg(c.p_HC.cast<LD>()).gap) <= kGapTol;
    }
    const LD rho = std::hypot(w.x(), w.y());
    return InsideHolePart(rho, w.z()) &&
           std::abs(LD(c.gap) + SurfaceDistance(rho, w.z())) <= kGapTol;
  }

  // Distance from a point to a rim circle of the peg.
  LD ToRim(const Vector3L& e, bool top) const {
    const Vector3L p = rot_.transpose() * (e - t_);
    return std::hypot(std::hypot(p.x(), p.y()) - r_, p.z() - (top ? L_ : 0));
  }

  // An edge crossing the peg near a rim, reported as the two circles' closest approach with
  // a negative gap: the edge point is inside the peg, at minus the gap from the rim, and that
  // distance is a local minimum along the edge.
  // An edge point on a rim to within the library's boundary slack: a touching contact, which
  // the library keeps on either side of the boundaries around the rim (rounding decides the
  // side), so that a contact at gap 0 cannot blink out.
  bool IsTouchingRim(const ContactPoint& c) const {
    if (!c.normal_on_peg || c.peg_feature.rfind("peg.rim", 0) != 0) return false;
    const LD d = ToRim(c.p_HC.cast<LD>(), c.peg_feature == "peg.rim.top");
    return d <= kBoundarySlack && std::abs(std::abs(LD(c.gap)) - d) <= kGapTol;
  }

  bool IsCrossingRim(const ContactPoint& c) const {
    if (!c.normal_on_peg || c.peg_feature.rfind("peg.rim", 0) != 0) return false;
    const bool top = c.peg_feature == "peg.rim.top";
    const Vector3L e = c.p_HC.cast<LD>();
    if (!(ToPeg(e).gap < 0) || std::abs(ToRim(e, top) + LD(c.gap)) > kGapTol) return false;
    const LD beta = std::atan2(e.y(), e.x()), radius = std::hypot(e.x(), e.y());
    constexpr LD kProbe = 1e-6L;  // rad: 1e-8 m along the edge
    for (const LD side : {-kProbe, kProbe}) {
      const Vector3L f(radius * std::cos(beta + side), radius * std::sin(beta + side), e.z());
      if (ToRim(f, top) < -LD(c.gap) - LD(kGapTol)) return false;
    }
    return true;
  }

  LD SurfaceDistance(LD rho, LD z) const {
    LD d = std::numeric_limits<LD>::infinity();
    for (Face f : kFaces) {
      if (f == Face::kChamfer && !chamfered_) continue;
      d = std::min(d, std::abs(Patch(f, rho, z).gap));
    }
    return d;
  }

  Vector3L RimPoint(bool top, LD psi) const { return RimPoint(top, std::cos(psi), std::sin(psi)); }
  Vector3L RimPoint(bool top, LD cs, LD sn) const {
    return t_ + rot_ * Vector3L(r_ * cs, r_ * sn, top ? L_ : 0);
  }

  // Signed distance from a point (hole frame) to the solid peg, which piece of the peg is
  // nearest, and how far the point is from a change of that answer.
  struct PegDistance {
    LD gap = 0;
    std::string piece;
    LD ambiguity = 0;
  };
  PegDistance ToPeg(const Vector3L& e) const {
    const Vector3L p = rot_.transpose() * (e - t_);
    const LD rho = std::hypot(p.x(), p.y()), h = p.z();
    PegDistance d;
    if (h > 0 && h < L_ && rho < r_) {
      const LD side = r_ - rho, bottom = h, top = L_ - h;
      const LD depth = std::min({side, bottom, top});
      d.gap = -depth;
      d.piece = depth == side ? "peg.side" : depth == bottom ? "peg.face.bottom" : "peg.face.top";
      std::vector<LD> others = {side, bottom, top};
      std::sort(others.begin(), others.end());
      d.ambiguity = others[1] - others[0];
      return d;
    }
    const LD over = std::max(rho - r_, LD(0));
    const LD beyond = h < 0 ? -h : (h > L_ ? h - L_ : 0);
    d.gap = std::hypot(over, beyond);
    const bool low = h < L_ / 2;
    if (beyond == 0) {
      d.piece = "peg.side";
      d.ambiguity = std::min(std::abs(h), std::abs(h - L_));
    } else if (over == 0) {
      d.piece = low ? "peg.face.bottom" : "peg.face.top";
      d.ambiguity = r_ - rho;
    } else {
      d.piece = low ? "peg.rim.bottom" : "peg.rim.top";
      d.ambiguity = std::min(rho - r_, beyond);
    }
    return d;
  }

  // Every local minimum, along every rim against every face and along every edge against
  // the peg, with gap below margin + kBand. Returns false if some pair is flat (a face or
  // ring contact, which the brute force does not judge).
  bool Run(double margin, std::vector<BruteContact>* out) const {
    for (const bool top : {false, true}) {
      for (const Face face : kFaces) {
        if (face == Face::kChamfer && !chamfered_) continue;
        const auto gap = [&](LD cs, LD sn) {
          const Vector3L q = RimPoint(top, cs, sn);
          return Patch(face, std::hypot(q.x(), q.y()), q.z()).gap;
        };
        const auto judge = [&](LD psi, BruteContact* c) {
          const Vector3L q = RimPoint(top, psi);
          const LD rho = std::hypot(q.x(), q.y());
          const PatchDistance d = Patch(face, rho, q.z());
          if (d.inset < -kBand) return false;  // the foot is on an edge: the edge's contact
          c->hole_feature = FaceName(face);
          c->peg_feature = top ? "peg.rim.top" : "peg.rim.bottom";
          c->p_HC = Vector3d(double(d.foot_rho * q.x() / rho), double(d.foot_rho * q.y() / rho),
                             double(d.foot_z));
          c->required = d.inset > kBand;
          if (d.gap < 0) {
            // Penetrating: only for the face it penetrates least (optional when another way
            // out is within kBand of it).
            const LD excess = -d.gap - SurfaceDistance(rho, q.z());
            if (excess > kBand) return false;
            LD second = std::numeric_limits<LD>::infinity();
            for (Face other : kFaces) {
              if (other == face || (other == Face::kChamfer && !chamfered_)) continue;
              second = std::min(second, std::abs(Patch(other, rho, q.z()).gap));
            }
            if (second + d.gap <= kBand) c->required = false;
          }
          return true;
        };
        if (!Search(gap, judge, double(r_), margin, out)) return false;
      }
    }
    struct Edge {
      LD radius, z;
      const char* name;
    };
    std::vector<Edge> edges = {{R_, -drop_, "hole.edge.mouth"}};
    if (chamfered_) edges.push_back({Rt_, 0, "hole.edge.chamfer"});
    for (const Edge& edge : edges) {
      const auto point = [&](LD beta) {
        return Vector3L(edge.radius * std::cos(beta), edge.radius * std::sin(beta), edge.z);
      };
      const auto gap = [&](LD cs, LD sn) {
        return ToPeg(Vector3L(edge.radius * cs, edge.radius * sn, edge.z)).gap;
      };
      const auto judge = [&](LD beta, BruteContact* c) {
        const PegDistance d = ToPeg(point(beta));
        c->hole_feature = edge.name;
        c->peg_feature = d.piece;
        c->p_HC = point(beta).cast<double>();
        c->required = d.ambiguity > kBand;
        return true;
      };
      if (!Search(gap, judge, double(edge.radius), margin, out)) return false;
    }
    return true;
  }

 private:
  // The cosines and sines of the sample angles, computed once.
  static const std::vector<std::pair<LD, LD>>& Table() {
    static const std::vector<std::pair<LD, LD>> table = [] {
      std::vector<std::pair<LD, LD>> t(kBruteSamples);
      for (int i = 0; i < kBruteSamples; ++i) {
        const LD x = 2 * std::numbers::pi_v<LD> * i / kBruteSamples;
        t[i] = {std::cos(x), std::sin(x)};
      }
      return t;
    }();
    return table;
  }

  // gap(cos x, sin x) along a turn; judge(x, &contact) names and classifies a minimum.
  template <class Gap, class Judge>
  bool Search(const Gap& gap, const Judge& judge, double radius, double margin,
              std::vector<BruteContact>* out) const {
    constexpr LD kStep = 2 * std::numbers::pi_v<LD> / kBruteSamples;
    const auto at = [&](LD x) { return gap(std::cos(x), std::sin(x)); };
    const auto& table = Table();
    std::vector<LD> g(kBruteSamples);
    for (int i = 0; i < kBruteSamples; ++i) g[i] = gap(table[i].first, table[i].second);
    const auto [lo, hi] = std::minmax_element(g.begin(), g.end());
    if (*lo >= margin + kBand) return true;
    if (*hi - *lo < kBruteFlat) return false;  // a face or a ring: not for the brute force
    for (int i = 0; i < kBruteSamples; ++i) {
      const LD prev = g[(i + kBruteSamples - 1) % kBruteSamples];
      const LD next = g[(i + 1) % kBruteSamples];
      // The sampled minimum is within (curvature * step^2) ~ 1e-9 m of the true one.
      if (!(g[i] < prev && g[i] <= next) || g[i] >= margin + 1e-7) continue;
      // Golden section on [x - step, x + step].
      constexpr LD kInvPhi = 0.6180339887498948482045868343656381L;
      LD a = (i - 1) * kStep, b = (i + 1) * kStep;
      LD x1 = b - kInvPhi * (b - a), x2 = a + kInvPhi * (b - a);
      LD f1 = at(x1), f2 = at(x2);
      for (int it = 0; it < 90; ++it) {
        if (f1 < f2) {
          b = x2, x2 = x1, f2 = f1;
          x1 = b - kInvPhi * (b - a), f1 = at(x1);
        } else {
          a = x1, x1 = x2, f1 = f2;
          x2 = a + kInvPhi * (b - a), f2 = at(x2);
        }
      }
      const LD x = f1 < f2 ? x1 : x2;
      const LD f = std::min(f1, f2);
      if (f >= margin + kBand) continue;
      BruteContact c;
      c.gap = double(f);
      if (!judge(x, &c)) continue;
      if (c.gap > margin - kBand) c.required = false;
      // How well the minimum's position is known: where the gap is within the brute force's
      // rounding of its minimum, sqrt(2 noise / curvature) along the parameter.
      constexpr LD kProbe = 1e-4L;
      const LD curvature = (at(x + kProbe) + at(x - kProbe) - 2 * f) / (kProbe * kProbe);
      const double spread = curvature > 0 ? double(std::sqrt(2 * kBruteNoise / curvature)) : 1.0;
      c.point_tol = kPointTol + radius * spread;
      out->push_back(c);
    }
    return true;
  }

  LD r_, L_, R_, depth_, drop_, Rt_;
  bool chamfered_;
  Matrix3L rot_;
  Vector3L t_;
};

// Compares the library's contacts with the brute force's minima, both ways.
void CompareWithBruteForce(const Parts& parts, const Eigen::Isometry3d& X_HP, double margin,
                           int* compared) {
  std::vector<BruteContact> brute;
  if (!Oracle(parts, X_HP).Run(margin, &brute)) return;
  const std::vector<ContactPoint> found = FindChecked(parts, X_HP, margin);
  std::ostringstream context;
  context.precision(17);
  context << "pose\n" << X_HP.matrix() << "\nlibrary:\n" << Describe(found) << "brute force:\n";
  for (const BruteContact& b : brute) {
    context << "  " << b.hole_feature << " / " << b.peg_feature << " gap " << b.gap << " at ("
            << b.p_HC.transpose() << ") tol " << b.point_tol << (b.required ? "" : " optional")
            << "\n";
  }
  SCOPED_TRACE(context.str());
  const auto matches = [](const ContactPoint& c, const BruteContact& b) {
    return c.hole_feature == b.hole_feature && c.peg_feature == b.peg_feature &&
           std::abs(c.gap - b.gap) <= kGapTol && (c.p_HC - b.p_HC).norm() <= b.point_tol;
  };
  for (const BruteContact& b : brute) {
    if (!b.required) continue;
    const bool hit = std::any_of(found.begin(), found.end(),
                                 [&](const ContactPoint& c) { return matches(c, b); });
    EXPECT_TRUE(hit) << "missing " << b.hole_feature << " / " << b.peg_feature << " gap " << b.gap;
  }
  const Oracle oracle(parts, X_HP);
  for (const ContactPoint& c : found) {
    // Every contact is a brute-force minimum or, penetrating, one of the two kinds that are
    // not minima of the distance to the other part: a rim buried under the bottom corner
    // (pushed out toward the corner circle) or an edge crossing the peg near a rim.
    const bool hit = std::any_of(brute.begin(), brute.end(),
                                 [&](const BruteContact& b) { return matches(c, b); });
    EXPECT_TRUE(hit || (c.gap < 0 && (oracle.IsNearestWayOut(c) || oracle.IsCrossingRim(c))) ||
                oracle.IsTouchingRim(c))
        << "not a minimum: " << Describe({c});
  }
  ++*compared;
}

// A nearly level peg off the axis, its bottom rim crossing the mouth edge at two points,
// sunk through the moment the rim touches the edge: the two edge-against-rim contacts carry
// on through zero (no pose in between without them), and past zero each is the two circles'
// closest approach with the edge point inside the peg (the oracle's distances, long double).
TEST(RoundHoleBruteForce, EdgeAgainstRimCarriesOnThroughZero) {
  const Parts& parts = kSharp;
  const auto pose = [](double z) { return PegPose(Vector3d(8e-3, 1e-3, z), 3e-3, 0.4, 1.1); };
  const auto rim_gaps = [&](double z) {
    std::vector<double> gaps;
    for (const ContactPoint& c : FindChecked(parts, pose(z), 1e-3)) {
      if (c.hole_feature == "hole.edge.mouth" && c.peg_feature == "peg.rim.bottom") {
        gaps.push_back(c.gap);
      }
    }
    return gaps;
  };
  // The touching height, by bisection on the smaller of the two gaps.
  double hi = 1e-3, lo = -1e-3;
  ASSERT_EQ(rim_gaps(hi).size(), 2u);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const std::vector<double> g = rim_gaps(mid);
    ASSERT_EQ(g.size(), 2u) << "an edge-against-rim contact vanished at z = " << mid;
    (std::min(g[0], g[1]) > 0 ? hi : lo) = mid;
  }
  for (const double dz : {1e-9, -1e-9, -1e-7, -1e-5}) {
    const Eigen::Isometry3d X = pose(hi + dz);
    const Oracle oracle(parts, X);
    int crossing = 0;
    for (const ContactPoint& c : FindChecked(parts, X, 1e-3)) {
      if (c.hole_feature != "hole.edge.mouth" || c.peg_feature != "peg.rim.bottom") continue;
      ++crossing;
      if (c.gap < 0) {
        EXPECT_TRUE(oracle.IsCrossingRim(c)) << Describe({c});
      }
    }
    EXPECT_EQ(crossing, 2) << "dz " << dz;
  }
}

// A 5 mm thick disc of radius 10 mm leaning at 80 deg across the mouth, sunk until the mouth
// edge cuts about 0.3 mm into the corner between its bottom face and its side, at a shallow
// angle: inside the peg, no piece of it has its own minimum there (found by a soak run of
// RandomNearContactPoses). The cut is still reported, pushed out the nearest way, at the true
// depth of its edge point (the oracle's signed distance to the solid peg, long double).
TEST(RoundHoleBruteForce, EdgeCuttingThePegCornerIsReported) {
  const Parts parts = MakeParts(10e-3, 5e-3, 0.010001064164286479, 20e-3);
  const double rho = 0.0080764765914247486, phi = 3.4454548466510975;
  const Eigen::Isometry3d X = PegPose(Vector3d(rho * std::cos(phi), rho * std::sin(phi), 0.0095),
                                      1.3915493161286425, 0.16638308562006199, 2.690805028552516);
  const Oracle oracle(parts, X);
  const auto contacts = FindChecked(parts, X, 1e-9);
  SCOPED_TRACE(Describe(contacts));
  double deepest = 0;
  for (const ContactPoint& c : contacts) {
    EXPECT_EQ(c.hole_feature, "hole.edge.mouth");
    EXPECT_TRUE(oracle.IsNearestWayOut(c) || oracle.IsCrossingRim(c));
    deepest = std::min(deepest, c.gap);
  }
  EXPECT_LT(deepest, -1e-4);
}

// Two-point poses of PHYSICS.md §8: tilt theta, bottom rim on the +x wall at depth l below the
// bore edge, side on the bore edge at -x (l tan(theta) = 2R - r (cos + sec)), then perturbed by
// a fraction of the margin, turned about the hole axis and spun about the peg axis.
TEST(RoundHoleBruteForce, TwoPointPoses) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> unit(0, 1);
  constexpr double kMargin = 2e-6;
  int compared = 0;
  for (int i = 0; i < test_support::Samples(120); ++i) {
    const double r = 10e-3;
    const double clearance = 1e-6 * std::pow(50.0, unit(rng));  // 1 um .. 50 um
    const bool chamfer = i % 3 == 2;
    const Parts parts = MakeParts(r, i % 4 == 1 ? 12e-3 : 60e-3, r + clearance, 30e-3,
                                  chamfer ? 1e-3 : 0, (30 + 30 * unit(rng)) * kDeg);
    const double R = parts.hole.radius, drop = Drop(parts.hole);
    // Depth 0.5 .. 10 mm, and a tilt small enough for the rim's deepest point to stay in the
    // plane of tilt (offset >= r sin tan theta).
    const double l_target = 0.5e-3 + 9.5e-3 * unit(rng);
    double theta = 2 * clearance / l_target;
    theta = std::min(theta, 0.9 * std::sqrt(2 * clearance / r));
    const double l = (2 * R - r * (std::cos(theta) + 1 / std::cos(theta))) / std::tan(theta);
    ASSERT_GT(l, 0);
    const Vector3d perturb((unit(rng) - 0.3) * kMargin, (unit(rng) - 0.5) * kMargin,
                           (unit(rng) - 0.3) * kMargin);
    const Vector3d c = Vector3d(R - r * std::cos(theta), 0, -drop - l) + perturb;
    const Eigen::Isometry3d X = PegPose(c, theta, 2 * kPi * unit(rng), 2 * kPi * unit(rng));
    CompareWithBruteForce(parts, X, kMargin, &compared);
    if (HasFatalFailure() || HasNonfatalFailure()) return;
  }
  EXPECT_EQ(compared, test_support::Samples(120));
}

// Tilted beyond the entry angle acos(r / R), the bottom rim can only dip into the mouth. Its
// two points farthest from the axis, symmetric about the plane of tilt, are at distance R
// when the rim's centre is offset by sin(theta) sqrt(R^2 - r^2); they lie at the mouth when
// the centre is cos(theta) sqrt(R^2 - r^2) above it. Sunk by up to 10 um from there, they
// touch the wall just below the mouth while the mouth edge cuts into the side or the rim
// between them by up to about a micrometre: several contacts within the margin at once.
TEST(RoundHoleBruteForce, PosesTiltedBeyondTheEntryAngle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  constexpr double kMargin = 2e-6;
  int compared = 0;
  for (int i = 0; i < test_support::Samples(40); ++i) {
    const double r = 10e-3, clearance = 1e-6 * std::pow(50.0, unit(rng));
    const Parts parts = MakeParts(r, 60e-3, r + clearance, 30e-3);
    const double R = parts.hole.radius;
    const double theta = std::acos(r / R) * (1.1 + 1.5 * unit(rng));
    const double offset = std::sin(theta) * std::sqrt(R * R - r * r);
    const double z = std::cos(theta) * std::sqrt(R * R - r * r) - 1e-5 * unit(rng);
    const Eigen::Isometry3d X =
        PegPose(Vector3d(-offset, 0, z), theta, 2 * kPi * unit(rng), 2 * kPi * unit(rng));
    CompareWithBruteForce(parts, X, kMargin, &compared);
    if (HasFatalFailure() || HasNonfatalFailure()) return;
  }
  EXPECT_EQ(compared, test_support::Samples(40));
}

// Random poses near contact, in six families (cycled): (0) any tilt up to 90 deg, anywhere
// around the mouth; (1) nearly upright, offset over the chamfer face; (2) short and nearly
// upright, inside the clearance, down to the bottom; (3) short and lying (60..90 deg) across
// the mouth, so that either rim and the side can land; (4) upside down (tilt 90..180 deg), top
// face first; (5) nearly level and off the axis, straddling the mouth, its rim crossing the
// edge circles (two edge-against-rim contacts at once). Holes with and without chamfer,
// clearances 1..50 um. Each peg is lowered from above the block until its smallest gap first
// reaches a random fraction of the margin: it lands on the top surface, the chamfer, an edge or the
// bottom, or wedges in the bore.
TEST(RoundHoleBruteForce, RandomNearContactPoses) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(0, 1);
  constexpr double kMargin = 5e-6;
  constexpr int kPoses = test_support::Samples(360);
  int compared = 0;
  for (int i = 0; i < kPoses; ++i) {
    const int family = i % 6;
    const double r = 10e-3, clearance = 1e-6 * std::pow(50.0, unit(rng));
    const bool chamfer = family == 1 || i % 2 == 1;
    const bool short_peg = family == 2 || family == 3 || (family == 0 && i % 3 == 0);
    const Parts parts =
        MakeParts(r, short_peg ? 5e-3 : 40e-3, r + clearance, 20e-3,
                  chamfer ? 0.2e-3 + 1e-3 * unit(rng) : 0, (20 + 50 * unit(rng)) * kDeg);
    const double w = parts.hole.chamfer;
    double tilt = 0, rho = 0;
    switch (family) {
      case 0:
        tilt = i % 2 == 0 ? 0.5 * kPi * unit(rng) : 0.05 * unit(rng) * unit(rng);
        rho = (parts.hole.radius + w + 2e-3) * std::sqrt(unit(rng));
        break;
      case 1:
        tilt = 0.02 * unit(rng);
        rho = clearance + w * unit(rng);
        break;
      case 2:
        tilt = 0.2 * clearance / parts.peg.length * unit(rng);
        rho = 0.3 * clearance * unit(rng);
        break;
      case 3:
        tilt = (60 + 30 * unit(rng)) * kDeg;
        rho = 15e-3 * unit(rng);
        break;
      case 4:
        tilt = (90 + 90 * unit(rng)) * kDeg;
        rho = 15e-3 * unit(rng);
        break;
      case 5:
        tilt = 0.03 * unit(rng);
        rho = clearance + w + 0.2e-3 + 12e-3 * unit(rng);
        break;
    }
    const double phi = 2 * kPi * unit(rng), yaw = 2 * kPi * unit(rng), spin = 2 * kPi * unit(rng);
    const auto pose = [&](double z) {
      return PegPose(Vector3d(rho * std::cos(phi), rho * std::sin(phi), z), tilt, yaw, spin);
    };
    // The placement uses the library; the judgement below is the brute force's alone.
    const auto smallest = [&](double z) {
      double g = 1.0;
      for (const ContactPoint& c : FindRoundHoleContacts(parts.peg, parts.hole, pose(z), 1.0)) {
        g = std::min(g, c.gap);
      }
      return g;
    };
    const double target = (unit(rng) - 0.2) * kMargin;
    // Down by half the distance left each time: distances change at most as fast as the
    // height, so the peg approaches its first contact from above and never sinks past it by
    // more than the 1 um floor of the step (unless the library misses a contact, which the
    // brute force below then finds). The floor keeps a peg moving past a wall it does not
    // approach (a gap that lowering does not close).
    constexpr double kMinStep = 1e-6;
    double z = parts.peg.length + r + 1e-3;  // no part of the peg below z = 1 mm
    bool landed = false;
    for (int step = 0; step < 50000 && !landed; ++step) {
      const double gap = smallest(z);
      landed = gap <= target + 0.1 * kMargin;
      if (!landed) z -= std::max(0.5 * (gap - target), kMinStep);
    }
    ASSERT_TRUE(landed) << "no contact on the way down";
    const double hi = z;
    CompareWithBruteForce(parts, pose(hi), kMargin, &compared);
    if (HasFatalFailure() || HasNonfatalFailure()) return;
  }
  EXPECT_EQ(compared, kPoses);
}

}  // namespace
}  // namespace finemotion::contact
