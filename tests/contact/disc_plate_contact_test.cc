// FindDiscPlateContacts (cylinder peg on a disc plate, the stacking task) against closed forms
// worked by hand, against the geometric properties every contact must have, against the task
// file through AnalyticContact, and against two independent brute forces on several hundred
// random near-contact poses (fixed seeds): dense sampling in long double of every rim against
// every face patch of the plate and of every edge circle against the solid peg, refined by
// golden section; and the distance between the two solids as a convex minimisation over the
// whole solid peg (nested golden sections), which no feature decomposition enters.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "contact/analytic_contact.h"
#include "contact/contact_state.h"
#include "io/task_loader.h"
#include "tests/support/sample_scale.h"

namespace finemotion::contact {
namespace {

using Eigen::Vector3d;
using LD = long double;
using Vector3L = Eigen::Matrix<LD, 3, 1>;
using Matrix3L = Eigen::Matrix<LD, 3, 3>;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

// Gap agreement with closed forms and with the brute forces: 1000x tighter than the 1e-9 m
// the contract promises; both sides evaluate gaps from 1e-2 m coordinates (rounding 1e-18 m).
constexpr double kGapTol = 1e-12;
// A contact point on its surface, a witness on the peg's: the library lets a contact sit up to
// 1e-12 m past a feature boundary; everything else is rounding (1e-18 m).
constexpr double kSurfaceTol = 1e-11;
// Unit normals, to rounding of a normalised 3-vector.
constexpr double kUnitTol = 1e-12;
// Points worked by hand: coordinates of 4e-2 m, rounding ~1e-17 m, through a few operations.
constexpr double kHandPointTol = 1e-14;
// Position of a contact point: the 1e-9 m the contract promises, plus the brute force's own
// uncertainty along a flat minimum (see Search).
constexpr double kPointTol = 1e-9;
// A brute-force minimum closer than this to a feature boundary or to the margin may or may
// not be reported: the library's boundary slack is 1e-12 m, and the brute force locates a
// minimum to ~1e-10 m along a flat gap function.
constexpr double kBand = 1e-10;
// The library's slack on feature boundaries (kBoundaryTolerance in revolved_contact.h).
constexpr double kBoundarySlack = 1e-12;
// Rounding of the brute force's long double gaps: 4e-2 m coordinates * 1.1e-19 (x2).
constexpr double kBruteNoise = 1e-20;
// A pair whose gap varies by less than this along a turn is a face or a ring, where every
// point is a minimum: the brute force leaves such poses to the closed-form tests.
constexpr double kBruteFlat = 1e-12;
// Brute-force resolution: 20000 samples per turn separate minima 3e-4 rad apart.
constexpr int kBruteSamples = 20000;
// Golden-section steps per level of the solid-distance oracle: 0.618^64 of a 6e-2 m range is
// 2e-15 m, so each level's minimum is within that of the true one even at a kink (the
// distance is 1-Lipschitz); three nested levels stay far below kGapTol.
constexpr int kGoldenSteps = 64;
// Probe step (m along the peg, and that over r in angle) to confirm that a side-against-side
// contact is a local minimum of the peg side's distance to the plate's side.
constexpr double kSideProbe = 1e-5;

// ---- parts and poses ---------------------------------------------------------------------

struct Parts {
  geometry::Peg peg;
  geometry::Plate plate;
};

Parts MakeParts(double r, double L, double plate_radius, double depth) {
  Parts p;
  p.peg.shape = geometry::PegShape::kCylinder;
  p.peg.radius = r;
  p.peg.length = L;
  p.peg.mass = 0.2;
  p.plate.radius = plate_radius;
  p.plate.depth = depth;
  return p;
}

// The stacking task's parts (data/tasks/stacking.yaml): r = 15 mm, L = 60 mm, a plate of
// radius 40 mm, 10 mm thick.
const Parts kStack = MakeParts(15e-3, 60e-3, 40e-3, 10e-3);

// Peg with bottom centre c and axis a (unit), spun by `spin` about its axis, then the whole
// pose turned by `yaw` about H's z axis.
Eigen::Isometry3d AxisPose(const Vector3d& c, const Vector3d& a, double yaw = 0, double spin = 0) {
  const Eigen::AngleAxisd Rz(yaw, Vector3d::UnitZ());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Rz * Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), a) *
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
        << c.nhat_H.y() << ", " << c.nhat_H.z() << ")" << (c.normal_on_peg ? " on peg" : "")
        << "\n";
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

// Distance from the meridian point (rho, z) to the plate's surface, long double.
LD PlateSurfaceDistance(const geometry::Plate& plate, LD rho, LD z) {
  const LD R = plate.radius, depth = plate.depth;
  const LD zc = std::clamp(z, -depth, LD(0)), rc = std::min(rho, R);
  const LD top = std::hypot(rho - rc, z), bottom = std::hypot(rho - rc, z + depth);
  const LD side = std::hypot(rho - R, z - zc);
  return std::min({top, bottom, side});
}

// The pass-through backstop's contact (contact/convex_penetration.h): deeper than every
// feature contact, and no deeper than moving the peg along its normal needs to clear the
// plate — that move is the support gap along n, in closed form here (long double): the
// plate's farthest point along n less the peg's nearest.
void CheckPassThrough(const Parts& parts, const Eigen::Isometry3d& X_HP,
                      const std::vector<ContactPoint>& contacts, const ContactPoint& body) {
  EXPECT_EQ(body.hole_feature, "base.body");
  EXPECT_FALSE(body.normal_on_peg);
  for (const ContactPoint& c : contacts) EXPECT_LE(body.gap, c.gap);
  const Vector3L n = body.nhat_H.cast<LD>(), a = X_HP.linear().col(2).cast<LD>();
  const Vector3L c = X_HP.translation().cast<LD>();
  const LD plate_far = LD(parts.plate.radius) * std::hypot(n.x(), n.y()) +
                       std::max(LD(0), -LD(parts.plate.depth) * n.z());
  const LD peg_near = n.dot(c) + std::min(LD(0), LD(parts.peg.length) * n.dot(a)) -
                      LD(parts.peg.radius) * (n - n.dot(a) * a).norm();
  EXPECT_LE(LD(-body.gap), plate_far - peg_near + LD(kGapTol));
}

// Checks what every contact must satisfy: finite, unit normal, point on the named plate
// feature, witness p + gap n on the named peg feature, normal the named surface's, sorted, no
// contact twice.
void CheckContactGeometry(const Parts& parts, const Eigen::Isometry3d& X_HP, double margin,
                          const std::vector<ContactPoint>& contacts) {
  const geometry::Plate& plate = parts.plate;
  const double r = parts.peg.radius, L = parts.peg.length, R = plate.radius;
  const Vector3d a = X_HP.linear().col(2);
  for (const ContactPoint& c : contacts) {
    SCOPED_TRACE(Describe({c}));
    ASSERT_TRUE(c.p_HC.allFinite() && c.nhat_H.allFinite() && std::isfinite(c.gap));
    EXPECT_NEAR(c.nhat_H.norm(), 1.0, kUnitTol);
    EXPECT_LT(c.gap, margin);
    if (c.peg_feature == "peg.body") {
      CheckPassThrough(parts, X_HP, contacts, c);
      continue;
    }
    const Vector3d& p = c.p_HC;
    const double rho = p.head<2>().norm();
    const Vector3d radial_H = rho > 0 ? Vector3d(p.x() / rho, p.y() / rho, 0) : Vector3d::UnitX();
    EXPECT_LE(PlateSurfaceDistance(plate, rho, p.z()), kSurfaceTol) << "point off the plate";
    Vector3d n_face = Vector3d::UnitZ();
    if (c.hole_feature == "base.top") {
      EXPECT_NEAR(p.z(), 0.0, kSurfaceTol);
      EXPECT_LE(rho, R + kSurfaceTol);
    } else if (c.hole_feature == "base.bottom") {
      EXPECT_NEAR(p.z(), -plate.depth, kSurfaceTol);
      EXPECT_LE(rho, R + kSurfaceTol);
      n_face = -Vector3d::UnitZ();
    } else if (c.hole_feature == "base.side") {
      EXPECT_NEAR(rho, R, kSurfaceTol);
      EXPECT_LE(p.z(), kSurfaceTol);
      EXPECT_GE(p.z(), -plate.depth - kSurfaceTol);
      n_face = radial_H;
    } else if (c.hole_feature == "base.edge.top" || c.hole_feature == "base.edge.bottom") {
      EXPECT_NEAR(rho, R, kSurfaceTol);
      EXPECT_NEAR(p.z(), c.hole_feature == "base.edge.top" ? 0.0 : -plate.depth, kSurfaceTol);
    } else {
      ADD_FAILURE() << "unknown plate feature " << c.hole_feature;
    }
    const bool on_edge = c.hole_feature.rfind("base.edge", 0) == 0;
    EXPECT_EQ(c.normal_on_peg, on_edge);
    if (!on_edge) {
      EXPECT_LE((c.nhat_H - n_face).norm(), kUnitTol) << "not the face's normal";
    }
    // The witness, in the peg frame.
    const Vector3d w_P = X_HP.inverse() * Vector3d(p + c.gap * c.nhat_H);
    const double rho_a = w_P.head<2>().norm(), h = w_P.z();
    const Vector3d radial_P =
        rho_a > 0 ? Vector3d(w_P.x() / rho_a, w_P.y() / rho_a, 0) : Vector3d::UnitX();
    if (c.peg_feature == "peg.rim.bottom" || c.peg_feature == "peg.rim.top") {
      EXPECT_NEAR(h, c.peg_feature == "peg.rim.bottom" ? 0.0 : L, kSurfaceTol);
      EXPECT_NEAR(rho_a, r, kSurfaceTol);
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
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const bool same = contacts[i].hole_feature == contacts[j].hole_feature &&
                        (contacts[i].p_HC - contacts[j].p_HC).norm() <= kGapTol &&
                        std::abs(contacts[i].gap - contacts[j].gap) <= kGapTol;
      EXPECT_FALSE(same) << "twice:\n" << Describe({contacts[j], contacts[i]});
    }
  }
  for (std::size_t i = 1; i < contacts.size(); ++i) {
    const ContactPoint& x = contacts[i - 1];
    const ContactPoint& y = contacts[i];
    EXPECT_LE(std::tie(x.hole_feature, x.peg_feature), std::tie(y.hole_feature, y.peg_feature));
  }
}

std::vector<ContactPoint> FindChecked(const Parts& parts, const Eigen::Isometry3d& X_HP,
                                      double margin) {
  std::vector<ContactPoint> contacts = FindDiscPlateContacts(parts.peg, parts.plate, X_HP, margin);
  CheckContactGeometry(parts, X_HP, margin, contacts);
  return contacts;
}

ContactState StateOf(const std::vector<ContactPoint>& contacts) {
  return ClassifyContacts(contacts, 3).state;
}

// ---- closed forms ------------------------------------------------------------------------

// Upright, bottom face flat on the top face, wholly inside the disc, at a height h above it:
// the bottom rim's three spanning points, each at gap h, classified as a face.
TEST(DiscPlateClosedForm, FlatOnThePlateIsAFace) {
  const Vector3d centre(5e-3, -3e-3, 0);
  for (const double h : {0.0, 2e-7, -3e-8}) {
    SCOPED_TRACE(h);
    const auto contacts = FindChecked(
        kStack, AxisPose(centre + h * Vector3d::UnitZ(), Vector3d::UnitZ(), 0, 0.7), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), 3u);
    for (const ContactPoint& c : contacts) {
      EXPECT_EQ(c.hole_feature, "base.top");
      EXPECT_EQ(c.peg_feature, "peg.rim.bottom");
      EXPECT_NEAR(c.gap, h, kGapTol);
      EXPECT_NEAR((c.p_HC - centre).norm(), kStack.peg.radius, kHandPointTol);
    }
    const ContactStateInfo info = ClassifyContacts(contacts, 3);
    EXPECT_EQ(info.state, ContactState::kFace);
    EXPECT_EQ(info.points, 3);
  }
  // Raised beyond the margin: nothing.
  EXPECT_TRUE(
      FindChecked(kStack, AxisPose(centre + 2e-6 * Vector3d::UnitZ(), Vector3d::UnitZ()), 1e-6)
          .empty());
}

// Flush and hanging over the edge (centre 5 mm inside it, the face reaching 10 mm beyond): the
// rim's arc over the disc (its two ends on the edge circle) and the edge circle's arc under
// the face, all at gap 0 with the normal +z: a face.
TEST(DiscPlateClosedForm, FlushOverTheEdgeIsAFace) {
  const double R = kStack.plate.radius, r = kStack.peg.radius;
  const auto contacts =
      FindChecked(kStack, AxisPose(Vector3d(R - 5e-3, 0, 0), Vector3d::UnitZ(), 0.3), 1e-9);
  SCOPED_TRACE(Describe(contacts));
  EXPECT_EQ(Select(contacts, "base.top", "peg.rim.bottom").size(), 3u);
  EXPECT_EQ(Select(contacts, "base.edge.top", "peg.face.bottom").size(), 3u);
  EXPECT_EQ(contacts.size(), 6u);
  for (const ContactPoint& c : contacts) {
    EXPECT_NEAR(c.gap, 0.0, kGapTol);
    EXPECT_LE((c.nhat_H - Vector3d::UnitZ()).norm(), kUnitTol);
  }
  // The arcs' ends: where the rim crosses the edge circle, x = (R^2 - r^2 + (R - 5mm)^2) /
  // (2 (R - 5mm)) in the frame turned by the yaw.
  const double d = R - 5e-3, x = (R * R - r * r + d * d) / (2 * d);
  int ends = 0;
  for (const ContactPoint& c : contacts) {
    const Vector3d p = Eigen::AngleAxisd(-0.3, Vector3d::UnitZ()) * c.p_HC;
    if (std::abs(p.x() - x) <= kHandPointTol) ++ends;
  }
  EXPECT_EQ(ends, 4);  // each of the two ends, once as a rim point and once as an edge point
  EXPECT_EQ(StateOf(contacts), ContactState::kFace);
}

// Tilted by theta (about y: axis (-sin, 0, cos), the peg's x axis (cos, 0, sin)), bottom
// centre (x0, y0, z0): the lowest rim point is c - r (cos, 0, sin), at height z0 - r sin.
TEST(DiscPlateClosedForm, TiltedPegTouchesAtItsLowRim) {
  const double r = kStack.peg.radius;
  for (const double theta : {1 * kDeg, 10 * kDeg, 40 * kDeg}) {
    for (const double yaw : {0.0, 2.0}) {
      SCOPED_TRACE(theta);
      const double x0 = 7e-3, y0 = -4e-3, gap = 3e-7;
      const double z0 = r * std::sin(theta) + gap;
      const Vector3d a(-std::sin(theta), 0, std::cos(theta));
      const auto contacts = FindChecked(kStack, AxisPose(Vector3d(x0, y0, z0), a, yaw, 1.3), 1e-6);
      SCOPED_TRACE(Describe(contacts));
      ASSERT_EQ(contacts.size(), 1u);
      const ContactPoint& c = contacts[0];
      EXPECT_EQ(c.hole_feature, "base.top");
      EXPECT_EQ(c.peg_feature, "peg.rim.bottom");
      EXPECT_NEAR(c.gap, z0 - r * std::sin(theta), kGapTol);
      const Vector3d expected =
          Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Vector3d(x0 - r * std::cos(theta), y0, 0);
      EXPECT_LE((c.p_HC - expected).norm(), kHandPointTol);
      EXPECT_EQ(StateOf(contacts), ContactState::kOnePoint);
    }
  }
}

// Bottom face resting on the top edge: axis a = (sin, 0, cos) (the face dips toward +x), bottom
// centre 8 mm beyond the edge. The edge point highest along the axis is e = (R, 0, 0); the face
// plane a.(x - c) = 0 meets z = 0 on the edge circle's tangent at e, so no other point of
// the rim is over the disc, and the gap is a.c - a.e.
TEST(DiscPlateClosedForm, BottomFaceOnTheTopEdge) {
  const double R = kStack.plate.radius;
  for (const double theta : {3 * kDeg, 10 * kDeg, 25 * kDeg}) {
    SCOPED_TRACE(theta);
    const double gap = 4e-7, x0 = R + 8e-3;
    const Vector3d a(std::sin(theta), 0, std::cos(theta));
    const double z0 = (gap - std::sin(theta) * (x0 - R)) / std::cos(theta);
    const double yaw = 0.9;
    const auto contacts = FindChecked(kStack, AxisPose(Vector3d(x0, 0, z0), a, yaw, 0.2), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), 1u);
    const ContactPoint& c = contacts[0];
    EXPECT_EQ(c.hole_feature, "base.edge.top");
    EXPECT_EQ(c.peg_feature, "peg.face.bottom");
    EXPECT_TRUE(c.normal_on_peg);
    EXPECT_NEAR(c.gap, a.x() * x0 + a.z() * z0 - a.x() * R, kGapTol);
    const Eigen::AngleAxisd Rz(yaw, Vector3d::UnitZ());
    EXPECT_LE((c.p_HC - Rz * Vector3d(R, 0, 0)).norm(), kHandPointTol);
    EXPECT_LE((c.nhat_H - Rz * a).norm(), kUnitTol);
  }
}

// Side resting on the top edge, the peg leaning out over it: axis a = (cos, 0, -sin) (phi
// below the horizontal, pointing out past the edge), m = (sin, 0, cos) perpendicular to it,
// upward. The axis passes at r + gap above e = (R, 0, 0) along m, e at 20 mm along the axis;
// the bottom rim's lowest point is gap cos + 20 mm sin above the top face.
TEST(DiscPlateClosedForm, SideOnTheTopEdge) {
  const double R = kStack.plate.radius, r = kStack.peg.radius;
  for (const double phi : {5 * kDeg, 30 * kDeg}) {
    SCOPED_TRACE(phi);
    const double gap = 2e-7, s = 20e-3, yaw = -1.1;
    const Vector3d a(std::cos(phi), 0, -std::sin(phi)), m(std::sin(phi), 0, std::cos(phi));
    const Vector3d e(R, 0, 0);
    const Vector3d c = e + (r + gap) * m - s * a;
    const auto contacts = FindChecked(kStack, AxisPose(c, a, yaw, 2.5), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), 1u);
    const Eigen::AngleAxisd Rz(yaw, Vector3d::UnitZ());
    EXPECT_EQ(contacts[0].hole_feature, "base.edge.top");
    EXPECT_EQ(contacts[0].peg_feature, "peg.side");
    EXPECT_NEAR(contacts[0].gap, gap, kGapTol);
    EXPECT_LE((contacts[0].p_HC - Rz * e).norm(), kHandPointTol);
    EXPECT_LE((contacts[0].nhat_H - Rz * m).norm(), kUnitTol);
  }
}

// Lying on its side (axis horizontal at height r + gap): wholly on the disc, its two rims'
// lowest points, a line; hanging over the edge, the bottom rim's lowest point and the edge
// circle where it crosses the contact line, x = sqrt(R^2 - y0^2): a line again.
TEST(DiscPlateClosedForm, LyingOnItsSideIsALine) {
  const double R = kStack.plate.radius, r = kStack.peg.radius, L = kStack.peg.length;
  const double gap = 1e-7, y0 = 5e-3;
  {
    const auto contacts = FindChecked(
        kStack, AxisPose(Vector3d(-L / 2, y0, r + gap), Vector3d::UnitX(), 0, 0.4), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), 2u);
    EXPECT_EQ(Select(contacts, "base.top", "peg.rim.bottom").size(), 1u);
    EXPECT_EQ(Select(contacts, "base.top", "peg.rim.top").size(), 1u);
    for (const ContactPoint& c : contacts) {
      EXPECT_NEAR(c.gap, gap, kGapTol);
      EXPECT_NEAR(std::abs(c.p_HC.x()), L / 2, kHandPointTol);
      EXPECT_NEAR(c.p_HC.y(), y0, kHandPointTol);
    }
    const ContactStateInfo info = ClassifyContacts(contacts, 3);
    EXPECT_EQ(info.state, ContactState::kLine);
    EXPECT_EQ(info.points, 2);
  }
  {
    const double x0 = 10e-3;  // the far end at 70 mm, beyond the edge at 39.7 mm
    const auto contacts =
        FindChecked(kStack, AxisPose(Vector3d(x0, y0, r + gap), Vector3d::UnitX(), 0.5, 1.0), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), 2u);
    const auto rim = Select(contacts, "base.top", "peg.rim.bottom");
    const auto edge = Select(contacts, "base.edge.top", "peg.side");
    ASSERT_EQ(rim.size(), 1u);
    ASSERT_EQ(edge.size(), 1u);
    const Eigen::AngleAxisd Rz(0.5, Vector3d::UnitZ());
    EXPECT_LE((rim[0]->p_HC - Rz * Vector3d(x0, y0, 0)).norm(), kHandPointTol);
    EXPECT_LE((edge[0]->p_HC - Rz * Vector3d(std::sqrt(R * R - y0 * y0), y0, 0)).norm(),
              kHandPointTol);
    EXPECT_NEAR(rim[0]->gap, gap, kGapTol);
    EXPECT_NEAR(edge[0]->gap, gap, kGapTol);
    EXPECT_EQ(StateOf(contacts), ContactState::kLine);
  }
}

// Lying along y beside the plate at mid-thickness, its side against the plate's side: the two
// ruled surfaces cross at (R, 0, -5 mm), gap = x_axis - r - R.
TEST(DiscPlateClosedForm, SideAgainstTheSide) {
  const double R = kStack.plate.radius, r = kStack.peg.radius;
  const double gap = 3e-7;
  const auto contacts = FindChecked(
      kStack, AxisPose(Vector3d(R + r + gap, -20e-3, -5e-3), Vector3d::UnitY(), 0.2, 0.1), 1e-6);
  SCOPED_TRACE(Describe(contacts));
  ASSERT_EQ(contacts.size(), 1u);
  const Eigen::AngleAxisd Rz(0.2, Vector3d::UnitZ());
  EXPECT_EQ(contacts[0].hole_feature, "base.side");
  EXPECT_EQ(contacts[0].peg_feature, "peg.side");
  EXPECT_NEAR(contacts[0].gap, gap, kGapTol);
  EXPECT_LE((contacts[0].p_HC - Rz * Vector3d(R, 0, -5e-3)).norm(), kHandPointTol);
  EXPECT_LE((contacts[0].nhat_H - Rz * Vector3d::UnitX()).norm(), kUnitTol);
}

// Upright beside the plate, bottom 5 mm below its top: the bottom rim and the top edge meet
// the side along a vertical line; under the plate, the top rim on the bottom face.
TEST(DiscPlateClosedForm, BesideAndUnderThePlate) {
  const double R = kStack.plate.radius, r = kStack.peg.radius, L = kStack.peg.length;
  const double depth = kStack.plate.depth, gap = 5e-8;
  {
    const auto contacts =
        FindChecked(kStack, AxisPose(Vector3d(R + r + gap, 0, -5e-3), Vector3d::UnitZ()), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), 2u);
    ASSERT_EQ(Select(contacts, "base.side", "peg.rim.bottom").size(), 1u);
    ASSERT_EQ(Select(contacts, "base.edge.top", "peg.side").size(), 1u);
    for (const ContactPoint& c : contacts) EXPECT_NEAR(c.gap, gap, kGapTol);
    EXPECT_EQ(StateOf(contacts), ContactState::kLine);
  }
  {
    const double theta = 5 * kDeg;  // top rim's highest point r sin(theta) above its centre
    const Vector3d a(-std::sin(theta), 0, std::cos(theta));
    const Vector3d top_centre(3e-3, 0, -depth - gap - r * std::sin(theta));
    const auto contacts = FindChecked(kStack, AxisPose(top_centre - L * a, a), 1e-6);
    SCOPED_TRACE(Describe(contacts));
    ASSERT_EQ(contacts.size(), 1u);
    EXPECT_EQ(contacts[0].hole_feature, "base.bottom");
    EXPECT_EQ(contacts[0].peg_feature, "peg.rim.top");
    EXPECT_NEAR(contacts[0].gap, gap, kGapTol);
  }
}

TEST(DiscPlateClosedForm, FarAwayPosesAreEmpty) {
  for (const Vector3d& c :
       {Vector3d(0, 0, 0.1), Vector3d(0.2, 0, -5e-3), Vector3d(0, 0, -0.2), Vector3d(0, 0, 1e-3)}) {
    EXPECT_TRUE(FindChecked(kStack, AxisPose(c, Vector3d::UnitZ()), 1e-6).empty()) << c;
  }
}

// Pushed into the plate: every contact finite, the nearest way out. Flush and 1e-7 m deep: the
// face at -1e-7; beside the plate, 1e-7 m into its side below the top: out through the side.
TEST(DiscPlateDegenerate, PenetratingPosesGiveTheNearestWayOut) {
  const double R = kStack.plate.radius, r = kStack.peg.radius;
  {
    const auto contacts =
        FindChecked(kStack, AxisPose(Vector3d(1e-3, 2e-3, -1e-7), Vector3d::UnitZ()), 1e-9);
    ASSERT_EQ(contacts.size(), 3u);
    for (const ContactPoint& c : contacts) EXPECT_NEAR(c.gap, -1e-7, kGapTol);
    EXPECT_EQ(StateOf(contacts), ContactState::kFace);
  }
  {
    const auto contacts =
        FindChecked(kStack, AxisPose(Vector3d(R + r - 1e-7, 0, -5e-3), Vector3d::UnitZ()), 1e-9);
    SCOPED_TRACE(Describe(contacts));
    const auto rim = Select(contacts, "base.side", "peg.rim.bottom");
    ASSERT_EQ(rim.size(), 1u);
    EXPECT_NEAR(rim[0]->gap, -1e-7, kGapTol);
    const auto edge = Select(contacts, "base.edge.top", "peg.side");
    ASSERT_EQ(edge.size(), 1u);
    EXPECT_NEAR(edge[0]->gap, -1e-7, kGapTol);
  }
  {
    // Upright through the plate, its bottom face 0.1 um above the plate's: the bottom rim
    // would go out downwards, the body goes out upwards, 10 mm less 0.1 um (EPA's depth, to
    // its 1e-10 m tolerance and the rounding of a 1e6 scale).
    const double depth = kStack.plate.depth;
    const auto contacts =
        FindChecked(kStack, AxisPose(Vector3d(1e-3, 2e-3, -depth + 1e-7), Vector3d::UnitZ()), 1e-9);
    const auto body = Select(contacts, "base.body", "peg.body");
    ASSERT_EQ(body.size(), 1u) << Describe(contacts);
    EXPECT_NEAR(body[0]->gap, -(depth - 1e-7), 1e-9);
    EXPECT_NEAR(body[0]->nhat_H.z(), 1.0, 1e-9);
  }
  // Deep and odd poses: through the plate's middle, lying inside it, upside down in it.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int i = 0; i < 200; ++i) {
    const Vector3d a = Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const Vector3d c(30e-3 * unit(rng), 30e-3 * unit(rng), -5e-3 + 40e-3 * unit(rng));
    FindChecked(kStack, AxisPose(c, a, 0, 3 * unit(rng)), 1e-3);
    if (HasFailure()) return;
  }
}

TEST(DiscPlateInput, RejectsOtherShapesAndBadParts) {
  const Eigen::Isometry3d X = AxisPose(Vector3d(0, 0, 1e-3), Vector3d::UnitZ());
  Parts box = kStack;
  box.peg.shape = geometry::PegShape::kBox;
  EXPECT_THROW(FindDiscPlateContacts(box.peg, box.plate, X, 1e-6), std::invalid_argument);
  for (const double bad : {0.0, -1e-3, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    Parts p = kStack;
    p.plate.radius = bad;
    EXPECT_THROW(FindDiscPlateContacts(p.peg, p.plate, X, 1e-6), std::invalid_argument) << bad;
    p = kStack;
    p.plate.depth = bad;
    EXPECT_THROW(FindDiscPlateContacts(p.peg, p.plate, X, 1e-6), std::invalid_argument) << bad;
    p = kStack;
    p.peg.radius = bad;
    EXPECT_THROW(FindDiscPlateContacts(p.peg, p.plate, X, 1e-6), std::invalid_argument) << bad;
    p = kStack;
    p.peg.length = bad;
    EXPECT_THROW(FindDiscPlateContacts(p.peg, p.plate, X, 1e-6), std::invalid_argument) << bad;
  }
}

// The task file of the stacking task: AnalyticContact takes it and answers as the function
// does; set down flat with the task's 1 deg tilt, the peg touches at its low rim point.
TEST(DiscPlateTask, AnalyticContactOnTheStackingTask) {
  const io::Task task =
      io::LoadTask(std::filesystem::path(FINEMOTION_SOURCE_DIR) / "data/tasks/stacking.yaml");
  ASSERT_TRUE(task.base.has_value());
  const AnalyticContact model(task);
  const double r = task.peg.radius;
  const Eigen::Isometry3d flush = AxisPose(Vector3d(1e-3, 0, 0), Vector3d::UnitZ());
  const auto flat = model.FindContacts(flush);
  EXPECT_EQ(StateOf(flat), ContactState::kFace);
  EXPECT_EQ(flat.size(), 3u);
  const double theta = task.uncertainty.orientation;
  const Vector3d a(-std::sin(theta), 0, std::cos(theta));
  const Eigen::Isometry3d tilted = AxisPose(Vector3d(1e-3, 0, r * std::sin(theta)), a);
  const auto tilt = model.FindContacts(tilted, 1e-6);
  ASSERT_EQ(tilt.size(), 1u);
  EXPECT_EQ(tilt[0].hole_feature, "base.top");
  EXPECT_NEAR(tilt[0].gap, 0.0, kGapTol);
  const auto direct = FindDiscPlateContacts(task.peg, *task.base, tilted, 1e-6);
  ASSERT_EQ(direct.size(), 1u);
  EXPECT_EQ(direct[0].gap, tilt[0].gap);
}

// ---- brute force -------------------------------------------------------------------------

// A local minimum found by the brute force: the features, gap, point on the plate, how far the
// point may be from the library's, and whether the library must report it (it may omit minima
// within kBand of a feature boundary or of the margin).
struct BruteContact {
  std::string hole_feature;
  std::string peg_feature;
  double gap = 0;
  Vector3d p_HC = Vector3d::Zero();
  double point_tol = kPointTol;
  bool required = true;
};

enum class Face { kTop, kSide, kBottom };
constexpr Face kFaces[] = {Face::kTop, Face::kSide, Face::kBottom};
const char* FaceName(Face f) {
  switch (f) {
    case Face::kTop: return "base.top";
    case Face::kSide: return "base.side";
    case Face::kBottom: return "base.bottom";
  }
  return "";
}

// Distance from a meridian point to one face patch of the plate (foot clamped onto the patch),
// negative when the point is inside the plate; `inset` is how far the foot is inside the
// patch (negative: clamped to its boundary).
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
        R_(parts.plate.radius),
        depth_(parts.plate.depth),
        rot_(X_HP.linear().cast<LD>()),
        t_(X_HP.translation().cast<LD>()) {}

  bool Inside(LD rho, LD z) const { return z < 0 && z > -depth_ && rho < R_; }

  PatchDistance Patch(Face face, LD rho, LD z) const {
    PatchDistance d;
    switch (face) {
      case Face::kTop:
      case Face::kBottom:
        d.foot_rho = std::min(rho, R_), d.foot_z = face == Face::kTop ? 0 : -depth_;
        d.inset = R_ - rho;
        break;
      case Face::kSide:
        d.foot_rho = R_, d.foot_z = std::clamp(z, -depth_, LD(0));
        d.inset = std::min(-z, z + depth_);
        break;
    }
    d.gap = std::hypot(rho - d.foot_rho, z - d.foot_z);
    if (Inside(rho, z)) d.gap = -d.gap;
    return d;
  }

  LD SurfaceDistance(LD rho, LD z) const {
    LD d = std::numeric_limits<LD>::infinity();
    for (Face f : kFaces) d = std::min(d, std::abs(Patch(f, rho, z).gap));
    return d;
  }

  // Unsigned distance from a point (H) to the solid plate: 0 inside. Convex.
  LD ToPlate(const Vector3L& q) const {
    const LD rho = std::hypot(q.x(), q.y());
    const LD dz = q.z() > 0 ? q.z() : std::max(-depth_ - q.z(), LD(0));
    return std::hypot(std::max(rho - R_, LD(0)), dz);
  }

  // A penetrating contact is the nearest way out of its witness point: its gap is minus the
  // witness's distance to the other part's surface.
  bool IsNearestWayOut(const ContactPoint& c) const {
    if (c.normal_on_peg) return std::abs(LD(c.gap) - ToPeg(c.p_HC.cast<LD>()).gap) <= kGapTol;
    const Vector3L w = (c.p_HC + c.gap * c.nhat_H).cast<LD>();
    const LD rho = std::hypot(w.x(), w.y());
    return Inside(rho, w.z()) && std::abs(LD(c.gap) + SurfaceDistance(rho, w.z())) <= kGapTol;
  }

  LD ToRim(const Vector3L& e, bool top) const {
    const Vector3L p = rot_.transpose() * (e - t_);
    return std::hypot(std::hypot(p.x(), p.y()) - r_, p.z() - (top ? L_ : 0));
  }

  // An edge point on a rim to within the library's boundary slack: a touching contact.
  bool IsTouchingRim(const ContactPoint& c) const {
    if (!c.normal_on_peg || c.peg_feature.rfind("peg.rim", 0) != 0) return false;
    const LD d = ToRim(c.p_HC.cast<LD>(), c.peg_feature == "peg.rim.top");
    return d <= kBoundarySlack && std::abs(std::abs(LD(c.gap)) - d) <= kGapTol;
  }

  // An edge crossing the peg near a rim, reported as the two circles' closest approach with a
  // negative gap: the edge point is inside the peg, at minus the gap from the rim, and that
  // distance is a local minimum along the edge.
  bool IsCrossingRim(const ContactPoint& c) const {
    if (!c.normal_on_peg || c.peg_feature.rfind("peg.rim", 0) != 0) return false;
    const bool top = c.peg_feature == "peg.rim.top";
    const Vector3L e = c.p_HC.cast<LD>();
    if (!(ToPeg(e).gap < 0) || std::abs(ToRim(e, top) + LD(c.gap)) > kGapTol) return false;
    const LD beta = std::atan2(e.y(), e.x()), radius = std::hypot(e.x(), e.y());
    constexpr LD kProbe = 1e-6L;  // rad: 4e-8 m along the edge
    for (const LD side : {-kProbe, kProbe}) {
      const Vector3L f(radius * std::cos(beta + side), radius * std::sin(beta + side), e.z());
      if (ToRim(f, top) < -LD(c.gap) - LD(kGapTol)) return false;
    }
    return true;
  }

  // An edge-against-rim contact the sampled search cannot resolve: near the rim's plane the
  // distance has a minimum only about |gap| / R wide (under the 3e-4 rad sample step). It
  // counts when its edge point's nearest piece of the peg is that rim, its gap that distance,
  // and no edge point beside it (1e-9 .. 1e-3 rad away) is nearer.
  bool IsEdgeRimMinimum(const ContactPoint& c) const {
    if (!c.normal_on_peg || c.peg_feature.rfind("peg.rim", 0) != 0) return false;
    const bool top = c.peg_feature == "peg.rim.top";
    const Vector3L e = c.p_HC.cast<LD>();
    if (ToPeg(e).piece != c.peg_feature) return false;
    const LD d = ToRim(e, top);
    if (std::abs(d - LD(c.gap)) > kGapTol) return false;
    const LD beta = std::atan2(e.y(), e.x()), radius = std::hypot(e.x(), e.y());
    for (LD probe = 1e-9L; probe <= 1e-3L; probe *= 10) {
      for (const LD side : {-probe, probe}) {
        const Vector3L f(radius * std::cos(beta + side), radius * std::sin(beta + side), e.z());
        if (ToRim(f, top) < d - LD(kGapTol)) return false;
      }
    }
    return true;
  }

  // A side-against-side contact: its witness on the peg's side, its gap the witness's signed
  // distance to the plate's side cylinder, and that a local minimum over the peg's side (a
  // maximum of depth when penetrating: the same function).
  bool IsSideSideMinimum(const ContactPoint& c) const {
    if (c.normal_on_peg || c.peg_feature != "peg.side" || c.hole_feature != "base.side") {
      return false;
    }
    const Vector3L w = (c.p_HC + c.gap * c.nhat_H).cast<LD>();
    const Vector3L p = rot_.transpose() * (w - t_);
    const LD h = p.z(), psi = std::atan2(p.y(), p.x());
    const auto side_gap = [&](LD hh, LD pp) {
      const Vector3L q = t_ + rot_ * Vector3L(r_ * std::cos(pp), r_ * std::sin(pp), hh);
      return std::hypot(q.x(), q.y()) - R_;
    };
    const LD g0 = side_gap(h, psi);
    if (std::abs(g0 - LD(c.gap)) > kGapTol) return false;
    const LD dh = kSideProbe, dpsi = kSideProbe / r_;
    for (const LD sh : {-1, 0, 1}) {
      for (const LD sp : {-1, 0, 1}) {
        if (sh == 0 && sp == 0) continue;
        if (side_gap(h + sh * dh, psi + sp * dpsi) < g0) return false;
      }
    }
    return true;
  }

  Vector3L RimPoint(bool top, LD psi) const { return RimPoint(top, std::cos(psi), std::sin(psi)); }
  Vector3L RimPoint(bool top, LD cs, LD sn) const {
    return t_ + rot_ * Vector3L(r_ * cs, r_ * sn, top ? L_ : 0);
  }

  // Signed distance from a point (H) to the solid peg, which piece of the peg is nearest, and
  // how far the point is from a change of that answer.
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

  // Every local minimum, along every rim against every face patch and along every edge circle
  // against the peg, with gap below margin + kBand. Returns false if some pair is flat (a face,
  // a line or a ring, which the brute force does not judge).
  bool Run(double margin, std::vector<BruteContact>* out) const {
    for (const bool top : {false, true}) {
      for (const Face face : kFaces) {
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
            if (-d.gap - SurfaceDistance(rho, q.z()) > kBand) return false;
            LD second = std::numeric_limits<LD>::infinity();
            for (Face other : kFaces) {
              if (other != face) second = std::min(second, std::abs(Patch(other, rho, q.z()).gap));
            }
            if (second + d.gap <= kBand) c->required = false;
          }
          return true;
        };
        if (!Search(gap, judge, double(r_), margin, out)) return false;
      }
    }
    for (const bool top : {true, false}) {
      const LD z = top ? 0 : -depth_;
      const char* name = top ? "base.edge.top" : "base.edge.bottom";
      const auto point = [&](LD beta) {
        return Vector3L(R_ * std::cos(beta), R_ * std::sin(beta), z);
      };
      const auto gap = [&](LD cs, LD sn) { return ToPeg(Vector3L(R_ * cs, R_ * sn, z)).gap; };
      const auto judge = [&](LD beta, BruteContact* c) {
        const PegDistance d = ToPeg(point(beta));
        c->hole_feature = name;
        c->peg_feature = d.piece;
        c->p_HC = point(beta).cast<double>();
        c->required = d.ambiguity > kBand;
        return true;
      };
      if (!Search(gap, judge, double(R_), margin, out)) return false;
    }
    return true;
  }

  // The distance between the two solids: min over the solid peg of the (convex) distance to
  // the solid plate, a convex function of the peg coordinates (x, y, h) over a convex domain,
  // so nested golden sections (h outermost, then x, then y over the chord) find it.
  LD SolidDistance() const {
    const auto at = [&](LD x, LD y, LD h) { return ToPlate(t_ + rot_ * Vector3L(x, y, h)); };
    const auto over_y = [&](LD x, LD h) {
      const LD half = std::sqrt(std::max(r_ * r_ - x * x, LD(0)));
      return Golden(-half, half, [&](LD y) { return at(x, y, h); });
    };
    const auto over_x = [&](LD h) { return Golden(-r_, r_, [&](LD x) { return over_y(x, h); }); };
    return Golden(0, L_, over_x);
  }

 private:
  template <class F>
  static LD Golden(LD a, LD b, const F& f) {
    constexpr LD kInvPhi = 0.6180339887498948482045868343656381L;
    LD x1 = b - kInvPhi * (b - a), x2 = a + kInvPhi * (b - a);
    LD f1 = f(x1), f2 = f(x2);
    for (int it = 0; it < kGoldenSteps; ++it) {
      if (f1 < f2) {
        b = x2, x2 = x1, f2 = f1;
        x1 = b - kInvPhi * (b - a), f1 = f(x1);
      } else {
        a = x1, x1 = x2, f1 = f2;
        x2 = a + kInvPhi * (b - a), f2 = f(x2);
      }
    }
    // The ends count too: a convex function's minimum over the interval may sit on one.
    return std::min({f1, f2, f(a), f(b)});
  }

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
    if (*hi - *lo < kBruteFlat) return false;
    for (int i = 0; i < kBruteSamples; ++i) {
      const LD prev = g[(i + kBruteSamples - 1) % kBruteSamples];
      const LD next = g[(i + 1) % kBruteSamples];
      // The sampled minimum is within (curvature * step^2) ~ 1e-9 m of the true one.
      if (!(g[i] < prev && g[i] <= next) || g[i] >= margin + 1e-7) continue;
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

  LD r_, L_, R_, depth_;
  Matrix3L rot_;
  Vector3L t_;
};

struct Tally {
  int compared = 0;      // poses judged by the per-pair brute force
  int solid = 0;         // poses whose smallest gap was checked against the solid distance
  double worst_gap = 0;  // largest |library - brute force| gap difference seen
};

// Compares the library's contacts with the brute forces: the per-pair minima both ways, and
// for separated poses the smallest gap with the distance between the solids.
void CompareWithBruteForce(const Parts& parts, const Eigen::Isometry3d& X_HP, double margin,
                           Tally* tally) {
  const Oracle oracle(parts, X_HP);
  const std::vector<ContactPoint> found = FindChecked(parts, X_HP, margin);
  std::ostringstream context;
  context.precision(17);
  context << "pose\n" << X_HP.matrix() << "\nlibrary:\n" << Describe(found);
  // The solid distance, for poses apart by more than the brute force's own band (touching and
  // penetrating ones have distance 0 and are judged by the per-pair search alone).
  const LD distance = oracle.SolidDistance();
  context << "solid distance " << double(distance) << "\n";
  if (distance > kBand) {
    double smallest = std::numeric_limits<double>::infinity();
    for (const ContactPoint& c : found) smallest = std::min(smallest, c.gap);
    if (distance < margin - kBand) {
      EXPECT_NEAR(smallest, double(distance), kGapTol) << context.str();
      tally->worst_gap = std::max(tally->worst_gap, std::abs(smallest - double(distance)));
      ++tally->solid;
    } else if (distance > margin + kBand) {
      EXPECT_TRUE(found.empty()) << context.str();
      ++tally->solid;
    }
  }
  std::vector<BruteContact> brute;
  if (!oracle.Run(margin, &brute)) return;
  context << "brute force:\n";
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
    const auto hit = std::find_if(found.begin(), found.end(),
                                  [&](const ContactPoint& c) { return matches(c, b); });
    if (hit != found.end()) {
      tally->worst_gap = std::max(tally->worst_gap, std::abs(hit->gap - b.gap));
    } else {
      EXPECT_FALSE(b.required) << "missing " << b.hole_feature << " / " << b.peg_feature << " gap "
                               << b.gap;
    }
  }
  for (const ContactPoint& c : found) {
    // Every contact is a brute-force minimum, the side-against-side minimum (which no
    // one-angle search sees), an edge-against-rim minimum too narrow for the sampling, or,
    // penetrating, one of the kinds that are not minima of the distance to the other part: a point
    // pushed out through a nearer face than its own search's, or an edge crossing the peg near a
    // rim.
    const bool hit = std::any_of(brute.begin(), brute.end(),
                                 [&](const BruteContact& b) { return matches(c, b); });
    EXPECT_TRUE(hit || oracle.IsSideSideMinimum(c) || oracle.IsEdgeRimMinimum(c) ||
                (c.gap < 0 && (oracle.IsNearestWayOut(c) || oracle.IsCrossingRim(c))) ||
                oracle.IsTouchingRim(c))
        << "not a minimum: " << Describe({c});
  }
  ++tally->compared;
}

// Random poses near contact, in six families (cycled): (0) any tilt up to 90 deg over the
// disc or its edge; (1) nearly level, straddling the edge; (2) lying (75..105 deg) across the
// plate or its edge; (3) any orientation, brought in sideways at the plate's height; (4)
// upside down (90..180 deg); (5) any orientation, raised from under the plate. Lowered (raised,
// moved in) until its smallest gap first reaches a random fraction of the margin, some below
// zero: it lands on a face, an edge or the side, or sinks slightly into them. A random point of
// the solid peg is placed over the disc (or at its height), so that every approach meets the
// plate.
TEST(DiscPlateBruteForce, RandomNearContactPoses) {
  std::mt19937 rng(20240917);
  std::uniform_real_distribution<double> unit(0, 1);
  constexpr double kMargin = 5e-6;
  constexpr int kPoses = test_support::Samples(360);
  Tally tally;
  for (int i = 0; i < kPoses; ++i) {
    const int family = i % 6;
    // Mostly the task's parts; every third pose a short, wide peg (a disc, r > L) on a thinner
    // plate, where the faces and edges dominate.
    const Parts parts = i % 3 == 2 ? MakeParts(12e-3, 4e-3, 30e-3, 3e-3) : kStack;
    const double pr = parts.peg.radius, pl = parts.peg.length;
    const double pR = parts.plate.radius, pd = parts.plate.depth;
    double tilt = 0;
    switch (family) {
      case 0: tilt = i % 2 == 0 ? 0.5 * kPi * unit(rng) : 0.05 * unit(rng) * unit(rng); break;
      case 1: tilt = 0.03 * unit(rng); break;
      case 2: tilt = (75 + 30 * unit(rng)) * kDeg; break;
      case 3: tilt = kPi * unit(rng); break;
      case 4: tilt = (90 + 90 * unit(rng)) * kDeg; break;
      case 5: tilt = kPi * unit(rng); break;
    }
    const double azimuth = 2 * kPi * unit(rng), spin = 2 * kPi * unit(rng);
    const Vector3d a(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                     std::cos(tilt));
    Eigen::Isometry3d X0 = AxisPose(Vector3d::Zero(), a, 0, spin);
    // The pivot: a random point of the solid peg (peg frame), placed at (px, py) in H.
    const double pivot_rho = pr * std::sqrt(unit(rng)), pivot_psi = 2 * kPi * unit(rng);
    const Vector3d pivot_P(pivot_rho * std::cos(pivot_psi), pivot_rho * std::sin(pivot_psi),
                           pl * unit(rng));
    const Vector3d pivot_H0 = X0.linear() * pivot_P;
    const double phi = 2 * kPi * unit(rng);
    const Vector3d radial(std::cos(phi), std::sin(phi), 0);
    // Over the disc, biased to its edge in families 1 and 2.
    const double place =
        family == 1 || family == 2 ? pR * (1 - 0.3 * unit(rng)) : pR * std::sqrt(unit(rng));
    Vector3d start = place * radial + Vector3d(0, 0, 0.2), direction = -Vector3d::UnitZ();
    if (family == 3) {
      start = 0.2 * radial - Vector3d(0, 0, pd * unit(rng)), direction = -radial;
    } else if (family == 5) {
      start = place * radial - Vector3d(0, 0, 0.2), direction = Vector3d::UnitZ();
    }
    const auto pose = [&](double travel) {
      Eigen::Isometry3d X = X0;
      X.translation() = start + travel * direction - pivot_H0;
      return X;
    };
    // The placement uses the library; the judgement is the brute forces' alone.
    const auto smallest = [&](double travel) {
      double g = 1.0;
      for (const ContactPoint& c : FindDiscPlateContacts(parts.peg, parts.plate, pose(travel), 1.0))
        g = std::min(g, c.gap);
      return g;
    };
    const double target = (unit(rng) - 0.2) * kMargin;
    // Forward by half the distance left each time: distances change at most as fast as the
    // travel, so the peg approaches its first contact from outside and never passes it by more
    // than the 1 um floor of the step (unless the library misses a contact, which the brute
    // forces then find).
    constexpr double kMinStep = 1e-6;
    double travel = 0;
    bool landed = false;
    for (int step = 0; step < 50000 && !landed; ++step) {
      const double gap = smallest(travel);
      landed = gap <= target + 0.1 * kMargin;
      if (!landed) travel += std::max(0.5 * (gap - target), kMinStep);
    }
    ASSERT_TRUE(landed) << "no contact on the way, pose " << i << ", travel " << travel
                        << ", smallest gap " << smallest(travel) << "\n"
                        << pose(travel).matrix();
    CompareWithBruteForce(parts, pose(travel), kMargin, &tally);
    if (HasFatalFailure() || HasNonfatalFailure()) return;
  }
  // Flat pairs (a face, a line) are left out of the per-pair comparison; random poses are
  // almost never flat.
  EXPECT_GE(tally.compared, kPoses * 9 / 10);
  EXPECT_GE(tally.solid, kPoses / 2);
  RecordProperty("compared", tally.compared);
  RecordProperty("solid", tally.solid);
  RecordProperty("worst_gap_m", std::to_string(tally.worst_gap));
  std::printf("[ figures  ] %d poses: %d per-pair, %d solid-distance; worst gap diff %.3g m\n",
              kPoses, tally.compared, tally.solid, tally.worst_gap);
}

}  // namespace
}  // namespace finemotion::contact
