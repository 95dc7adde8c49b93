// Exact contacts of a cylinder peg with a disc plate (the stacking task), in the hole frame H.
//
// The plate is the solid cylinder rho <= R_p, -depth <= z <= 0 about H's z axis. Cut by a
// meridian half-plane it is the rectangle (rho, z) in [0, R_p] x [-depth, 0]: the same
// meridian-profile picture as the round hole (cylinder_contact.cc) with the material inside
// the profile instead of outside. Its faces are the top disc ("base.top", z = 0), the side
// ("base.side", rho = R_p) and the bottom disc ("base.bottom", z = -depth); its convex
// corners the top and bottom edge circles ("base.edge.top", "base.edge.bottom"). Both solids
// are convex, so every local minimum of the distance between them is one of these pairs:
//
//   * a peg rim against the top or bottom face: the rim's lowest (highest) point, a first
//     harmonic in psi, or the arc of a level rim over the disc;
//   * a peg rim against the side: the gap |q_xy| - R_p is smallest where |q_xy|^2, a degree-2
//     trigonometric polynomial in psi, is (FindTrig2Extrema, minima this time);
//   * an edge circle against the peg's side, faces and rims: AddEdgeContacts, shared with the
//     round hole (it only sees the edge circle and the solid peg, not the material's side);
//     normal_on_peg is true for these, as for the hole's edges;
//   * the peg's side against the plate's side: two ruled surfaces whose normals are both
//     horizontal and opposite, so the common normal is the horizontal n perpendicular to the
//     peg axis a; the axis meets the meridian plane of n at one height: a closed form
//     (AddSideSideContact). Only when a is vertical is this a line contact, and then its ends
//     are rim-against-side and edge-against-side contacts, which the searches above report.
//
// The peg's faces against the plate's faces, its side against the plate's top or bottom and
// its faces against the plate's side are flat against flat or flat against a ruled surface:
// they touch only along segments or patches whose ends are the pairs above. A peg flush on
// the top face is reported, as cylinder_contact.cc reports a ring, by three points of its
// rim (the arc over the disc) and of the edge circle under its bottom face, all with the
// normal +z: contact_state.cc classifies a face; a peg lying on its side on the top face
// touches at its two rims' lowest points: a line.
//
// Penetration: a peg point inside the plate goes out through the face it is nearest to. The
// plate is convex, so the foot of an inside point on the plane (or cylinder) of its nearest
// face always lies on that face: this is the exact nearest way out, every value finite, and
// no coverage gap opens at the edges (unlike the hole part, which needs kNearEdgeRatio). An
// edge point inside the peg is handled by AddEdgeContacts the same way for the convex peg.
//
// Accuracy: as for the round hole, every gap is evaluated at the end from the contact geometry
// in H; the searches only locate the minima.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/analytic_contact.h"
#include "contact/convex_penetration.h"
#include "contact/detail/revolved_contact.h"
#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

// The peg, the searches and the edge circles against the peg: contact/detail/revolved_contact.h.
using namespace detail;  // NOLINT(google-build-using-namespace): this file is their user
using Eigen::Vector3d;

// The side-against-side pair is solved only when the peg axis leans from the vertical by more
// than this (|a_xy|, rad). Below it the common normal's direction is set by rounding (1e-16 /
// 1e-6 = 1e-10 rad, harmless), but for a nearly vertical axis the pair is a nearly flat line
// contact: its gap differs from the rim and edge contacts at the line's ends by at most
// (l |a_xy|)^2 / (2 R) < 1e-13 m over l = 60 mm on a 15 mm peg, so those ends stand for it.
constexpr double kVerticalAxis = 1e-6;

// Plate feature names (the contract of ContactPoint's hole_feature).
constexpr const char* kBaseTop = "base.top";
constexpr const char* kBaseSide = "base.side";
constexpr const char* kBaseBottom = "base.bottom";
constexpr const char* kBaseEdgeTop = "base.edge.top";
constexpr const char* kBaseEdgeBottom = "base.edge.bottom";

struct PlateModel {
  double radius = 0;  // R_p, of the top and bottom discs
  double depth = 0;   // bottom at z = -depth
};

struct Query {
  PlateModel plate;
  PegModel peg;
  double margin = 0;
};

enum class PlateFace { kTop, kSide, kBottom };

const char* FaceName(PlateFace face) {
  switch (face) {
    case PlateFace::kTop: return kBaseTop;
    case PlateFace::kSide: return kBaseSide;
    case PlateFace::kBottom: return kBaseBottom;
  }
  return "";
}

// Horizontal unit vector from H's z axis toward q (any one on the axis, where no side
// contact can be: such a point is a whole plate radius from the side).
Vector3d Outward(const Vector3d& q, double rho) {
  if (rho > 0) return Vector3d(q.x() / rho, q.y() / rho, 0);
  return Vector3d::UnitX();
}

// Whether the foot of the point (rho, z) on the face's plane or cylinder lies on the face.
bool InStrip(const PlateModel& plate, PlateFace face, double rho, double z) {
  constexpr double tol = kBoundaryTolerance;
  switch (face) {
    case PlateFace::kTop:
    case PlateFace::kBottom: return rho <= plate.radius + tol;
    case PlateFace::kSide: return z >= -plate.depth - tol && z <= tol;
  }
  return false;
}

// Whether the point (rho, z) is strictly inside the plate.
bool InsidePlate(const PlateModel& plate, double rho, double z) {
  return z < 0 && z > -plate.depth && rho < plate.radius;
}

// Adds the contact of the peg point q with a plate face, given the face's signed gap at q
// (exact where q's foot lies on the face). Outside the plate the point counts when its foot
// lies on the face; inside, it goes out through its nearest face (this one unless another is
// nearer by more than rounding), whose foot is on that face because the plate is convex.
void AddPointFaceContact(const Query& query, PlateFace face, const Vector3d& q, double gap,
                         const char* peg_name, std::vector<ContactPoint>* out) {
  if (!(gap < query.margin)) return;
  const PlateModel& plate = query.plate;
  const double rho = q.head<2>().norm();
  // The foot of q on a face, constructed on it exactly (not q - gap n, which rounds off it).
  const auto add = [&](PlateFace f, double g) {
    Vector3d p(q.x(), q.y(), 0), n = Vector3d::UnitZ();
    if (f == PlateFace::kBottom) p.z() = -plate.depth, n = -Vector3d::UnitZ();
    if (f == PlateFace::kSide) {
      n = Outward(q, rho);
      p = Vector3d(plate.radius * n.x(), plate.radius * n.y(), q.z());
    }
    out->push_back(MakeContact(p, n, g, peg_name, FaceName(f), false));
  };
  if (!InsidePlate(plate, rho, q.z())) {
    // Outside the plate a negative gap is rounding on the face, or the face's surface
    // extended beyond the face (the side's cylinder above the top), which is no contact.
    if (InStrip(plate, face, rho, q.z()) && gap >= -kBoundaryTolerance) add(face, gap);
    return;
  }
  const PlateFace faces[] = {PlateFace::kTop, PlateFace::kSide, PlateFace::kBottom};
  const double depths[] = {-q.z(), plate.radius - rho, q.z() + plate.depth};
  PlateFace nearest = face;
  double best = -gap;  // this face's depth: the same expression as depths[face], negated
  for (int i = 0; i < 3; ++i) {
    if (faces[i] != face && depths[i] < best - kBoundaryTolerance) {
      nearest = faces[i], best = depths[i];
    }
  }
  add(nearest, nearest == face ? gap : -best);
}

// The top (z = 0) or bottom (z = -depth) face: the rim's lowest (highest) point, or its arc
// over the disc when the rim is level.
void AddRimPlaneContacts(const Query& query, const Rim& rim, PlateFace face,
                         std::vector<ContactPoint>* out) {
  const PlateModel& plate = query.plate;
  const double r = query.peg.radius;
  const bool top = face == PlateFace::kTop;
  const double zc = r * query.peg.u.z(), zs = r * query.peg.v.z();
  const double spread = Hypot(zc, zs);
  // Lower bound of the face's gap over the rim.
  const double least = top ? rim.centre.z() - spread : -plate.depth - (rim.centre.z() + spread);
  if (least >= query.margin) return;
  if (rim.centre.head<2>().norm() - r > plate.radius + kBoundaryTolerance) return;

  Angles angles;
  if (spread > kFlatTolerance) {
    angles = top ? Angles{std::atan2(-zs, -zc)} : Angles{std::atan2(zs, zc)};
  } else {
    // Level rim: the arc of it over the disc, from |q_xy|^2 = p0 + m cos(psi - psi_c) <= R_p^2.
    const Trig2 t = RimRadiusSquared(query.peg, rim);
    const double m = Hypot(t.a1, t.b1);
    const double excess = t.p0 - plate.radius * plate.radius;
    const double inf = std::numeric_limits<double>::infinity();
    angles =
        SpreadOverArc(std::atan2(t.b1, t.a1) + kPi, m > 0 ? excess / m : (excess > 0 ? inf : -inf));
  }
  for (double psi : angles) {
    const Vector3d q = RimPoint(query.peg, rim, psi);
    AddPointFaceContact(query, face, q, top ? q.z() : -plate.depth - q.z(), rim.name, out);
  }
}

// The side: minima of the rim's distance from the plate axis, or a ring for a centred level
// rim.
void AddRimSideContacts(const Query& query, const Rim& rim, std::vector<ContactPoint>* out) {
  const PlateModel& plate = query.plate;
  const double r = query.peg.radius;
  const double z_spread = r * Hypot(query.peg.u.z(), query.peg.v.z());
  // No rim point at the side's heights: its foot cannot be on the side.
  if (rim.centre.z() - z_spread > kBoundaryTolerance) return;
  if (rim.centre.z() + z_spread < -plate.depth - kBoundaryTolerance) return;
  if (rim.centre.head<2>().norm() - r - plate.radius >= query.margin) return;

  const Trig2 t = RimRadiusSquared(query.peg, rim);
  Angles angles;
  if (t.Spread() <= kFlatTolerance * std::sqrt(t.p0)) {
    angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};  // centred, level: the rim is a ring round the side
  } else {
    angles = FindTrig2Extrema(t.a1, t.b1, t.a2, t.b2, /*want_max=*/false);
  }
  for (double psi : angles) {
    const Vector3d q = RimPoint(query.peg, rim, psi);
    AddPointFaceContact(query, PlateFace::kSide, q, q.head<2>().norm() - plate.radius, rim.name,
                        out);
  }
}

// The peg's side against the plate's side. With t the horizontal direction of the axis a and
// n = z x t, the peg's generator on the plate's side of the axis has outward normal -n where
// the plate's side has normal n: the axis point p = c + h a in the meridian plane of n
// (p . t = 0) gives the contact, p - r n on the peg and (R_p n, p_z) on the plate, gap
// |p . n| - r - R_p. Only strictly inside both sides: at h = 0 or L it is a rim's contact, at
// z = 0 or -depth an edge's, and those searches report it.
void AddSideSideContact(const Query& query, std::vector<ContactPoint>* out) {
  const PegModel& peg = query.peg;
  const PlateModel& plate = query.plate;
  constexpr double tol = kBoundaryTolerance;
  const double s = Hypot(peg.a.x(), peg.a.y());
  if (s <= kVerticalAxis) return;
  const double tx = peg.a.x() / s, ty = peg.a.y() / s;
  const double h = -(peg.c.x() * tx + peg.c.y() * ty) / s;
  if (!(h > tol && h < peg.length - tol)) return;
  const Vector3d p = peg.c + h * peg.a;
  if (!(p.z() < -tol && p.z() > -plate.depth + tol)) return;
  const double along = p.x() * -ty + p.y() * tx;
  const Vector3d n = along >= 0 ? Vector3d(-ty, tx, 0) : Vector3d(ty, -tx, 0);
  const double rho_p = std::abs(along);
  // The plate's axis within r of the peg's: the peg's generator is on the far side of the
  // plate's axis, deep inside; the other pairs report such a pose.
  if (!(rho_p > peg.radius)) return;
  const double gap = rho_p - peg.radius - plate.radius;
  const Vector3d q = p - peg.radius * n;
  // Inside the plate but nearer its top or bottom than its side: the peg's side cuts through
  // the top (bottom) edge circle, whose contact with the side AddEdgeContacts reports; a
  // side point pushed out through a face is not a contact of the peg's side (its normal would
  // not be the side's).
  if (InsidePlate(plate, rho_p - peg.radius, q.z()) &&
      std::min(-q.z(), q.z() + plate.depth) < -gap - kBoundaryTolerance) {
    return;
  }
  AddPointFaceContact(query, PlateFace::kSide, q, gap, kPegSide, out);
}

void CheckParts(const geometry::Peg& peg, const geometry::Plate& plate) {
  if (peg.shape != geometry::PegShape::kCylinder) {
    throw std::invalid_argument("FindDiscPlateContacts: needs a cylinder peg, got a " +
                                std::string(geometry::ToString(peg.shape)) + " peg");
  }
  if (!(peg.radius > 0 && peg.length > 0 && std::isfinite(peg.radius) &&
        std::isfinite(peg.length))) {
    throw std::invalid_argument(
        "FindDiscPlateContacts: peg radius and length must be > 0 and finite");
  }
  if (!(plate.radius > 0 && plate.depth > 0 && std::isfinite(plate.radius) &&
        std::isfinite(plate.depth))) {
    throw std::invalid_argument(
        "FindDiscPlateContacts: plate radius and depth must be > 0 and finite");
  }
}

}  // namespace

std::vector<ContactPoint> FindDiscPlateContacts(const geometry::Peg& peg,
                                                const geometry::Plate& plate,
                                                const Eigen::Isometry3d& X_HP, double margin) {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  FM_DEMAND(std::isfinite(margin) && margin >= 0, "margin must be >= 0 and finite");
  CheckParts(peg, plate);

  Query query;
  query.plate.radius = plate.radius;
  query.plate.depth = plate.depth;
  query.margin = margin;
  query.peg = MakePegModel(peg.radius, peg.length, X_HP);

  std::vector<ContactPoint> contacts;
  // The plate lies in -depth <= z <= 0: a peg a margin above or below that slab has no contact.
  const PegModel& p = query.peg;
  const double z_spread = p.radius * Hypot(p.a.x(), p.a.y());
  const double lowest = std::min(p.c.z(), p.c.z() + p.length * p.a.z()) - z_spread;
  const double highest = std::max(p.c.z(), p.c.z() + p.length * p.a.z()) + z_spread;
  if (lowest >= margin || highest <= -plate.depth - margin) return contacts;
  ConvexSolid solid;
  solid.shape = ConvexSolid::Shape::kCylinder;
  solid.radius = peg.radius;
  solid.length = peg.length;
  solid.X_HS = X_HP;
  contacts.reserve(8);  // a face (3 + 3 points) or a three-point state fits

  const Rim rims[] = {{p.c, kPegRimBottom}, {p.c + p.length * p.a, kPegRimTop}};
  for (const Rim& rim : rims) {
    AddRimPlaneContacts(query, rim, PlateFace::kTop, &contacts);
    AddRimPlaneContacts(query, rim, PlateFace::kBottom, &contacts);
    AddRimSideContacts(query, rim, &contacts);
  }
  AddSideSideContact(query, &contacts);
  // split_maxima: a nearly level peg hanging just over the edge has its rim close to the edge
  // circle where the circle crosses the peg's cylinder; those edge-against-rim minima are
  // narrower than the sampled search's 16 intervals resolve (a peg fell through the edge in the
  // brute-force test without it).
  AddEdgeContacts(query.peg, margin, {plate.radius, 0.0, kBaseEdgeTop}, &contacts,
                  /*split_maxima=*/true);
  AddEdgeContacts(query.peg, margin, {plate.radius, -plate.depth, kBaseEdgeBottom}, &contacts,
                  /*split_maxima=*/true);
  // One contact found twice (a rim point inside the plate found by two faces' searches and
  // pushed out through the same nearest face, say).
  RemoveDuplicateContacts(&contacts);
  SortContacts(contacts);
  AddPassThroughContact(solid, plate.radius, plate.depth, contacts);
  return contacts;
}

}  // namespace finemotion::contact
