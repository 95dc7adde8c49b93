// Exact contacts of a cylinder peg with a round hole (PHYSICS.md §10), in the hole frame H.
//
// The hole part's surface, cut by any half-plane through the hole axis (a meridian), is a
// polyline in (rho, z) = (distance from the axis, height): the top surface z = 0 for
// rho >= R + w, the chamfer face from (R + w, 0) down to (R, -h_c) (h_c = w tan(alpha)), the
// wall rho = R down to z = -depth and the bottom z = -depth for rho <= R. Its two convex
// corners are the edge circles ("hole.edge.chamfer" at R + w, "hole.edge.mouth" at R).
// The peg is convex, so every local minimum of the distance between the two solids is one
// of these feature pairs, each a search over one angle:
//
//   * a peg rim (bottom or top circle) against a hole face: the rim point psi that is a local
//     minimum of that face's gap, kept when its foot lies on the face (within the face's
//     "strip"). Plane faces (top, bottom): the gap is a first harmonic in psi, one minimum in
//     closed form. Wall: the gap R - |q_xy| is smallest where |q_xy|^2, a trigonometric
//     polynomial of degree 2, is largest: all its extrema come from the quadrant structure
//     of its derivative (FindTrig2Extrema), then a bracketed Newton polish. Chamfer: the gap
//     to the cone cos(alpha) (z + h_c) - sin(alpha) (rho - R) is not polynomial; its minima
//     are bracketed on 16 samples of its first and second derivative, then polished.
//   * a hole edge circle against the peg: e(beta) on the edge, its signed distance to the
//     solid peg, which is the side's (rho_a - r, with rho_a^2 again of degree 2 in beta), a
//     face's (a first harmonic) or a rim's (edge against rim: the two circles' distance,
//     bracketed like the chamfer). normal_on_peg is true for all of them: their normal is
//     the peg surface's (side, face), or depends on the peg's rim as much as on the edge
//     (edge against rim, where widening the friction cone by theta_u is the safe choice).
//
// A candidate only counts when its foot lies on the feature it was computed for; a foot
// exactly on a boundary belongs to both sides (kBoundaryTolerance).
//
// Penetration (gap < 0: a pose the simulator reaches only by rounding, or one a user asks
// about) is reported as the nearest way out, never the far side of the wall: a rim point
// inside the hole part goes out through its own face if that is the nearest, else through the
// nearest surface point when that is at least half as deep (near the edge between two faces,
// kNearEdgeRatio), or through the bottom corner circle when buried under it; an edge point
// inside the peg likewise through the nearest side or face, and near a rim as the two circles'
// closest approach with a negative gap, so that an edge-against-rim contact carries on through
// zero. Every value is finite; a penetration deeper than the distance to another feature may be
// reported only in part (the contact command refuses poses more than 1 um deep).
//
// Degenerate contacts: when a pair's gap is constant along the angle to kFlatTolerance (an
// upright peg's face on a plane or on an edge, a peg centred on the axis against the wall,
// the chamfer or an edge), the contact is a ring or an arc and is reported as three points:
// at 0, 120 and 240 deg of the angle for a full ring, the two ends and the middle for an arc.
//
// Accuracy: every gap is evaluated at the end directly from the contact geometry in H
// (coordinates of 1e-2 m, rounding ~1e-18 m); only the location of the minimum comes from
// the searches, and a location error of d psi changes a gap at its minimum by O(d psi^2).
//
// The peg's side of all this (the peg model, the one-angle searches, the arcs, the edge circles
// against the peg, deduplication) is shared with the disc plate (disc_plate_contact.cc) in
// contact/detail/revolved_contact.{h,cc}; this file keeps the hole's meridian profile.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/analytic_contact.h"
#include "contact/detail/revolved_contact.h"
#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

// The peg, the searches and the edge circles against the peg: contact/detail/revolved_contact.h.
using namespace detail;  // NOLINT(google-build-using-namespace): this file is their user
using Eigen::Vector3d;

// A penetrating candidate of one feature that another feature beats as the way out, by less
// than this factor, is near the edge between them and is pushed out the nearest way (see
// AddRimFaceContact). Any factor above 1 closes the gap in coverage at the edge; 2 keeps
// candidates that are plainly the other feature's (a rim 5 mm under the top plane, 1e-10 m
// into the wall) out.
constexpr double kNearEdgeRatio = 2;

// Hole feature names (the contract of ContactPoint's hole_feature).
constexpr const char* kHoleWall = "hole.wall";
constexpr const char* kHoleBottom = "hole.bottom";
constexpr const char* kHoleTop = "hole.top";
constexpr const char* kHoleChamfer = "hole.chamfer";
constexpr const char* kHoleEdgeMouth = "hole.edge.mouth";
constexpr const char* kHoleEdgeChamfer = "hole.edge.chamfer";

struct HoleModel {
  double radius = 0;      // R, the bore
  double depth = 0;       // bottom at z = -depth
  double chamfer = 0;     // w, horizontal width (0: sharp mouth)
  double drop = 0;        // h_c = w tan(alpha): the bore starts at z = -h_c
  double top_radius = 0;  // R + w: the top surface starts there
  double sin_alpha = 0;   // chamfer face angle from the top surface
  double cos_alpha = 1;
  double face_length = 0;  // length of the chamfer face along a meridian
  bool chamfered = false;
};

struct Query {
  HoleModel hole;
  PegModel peg;
  double margin = 0;
};

// ---- The hole's side: its faces in the meridian (rho, z) -------------------------------

enum class HoleFace { kTop, kChamfer, kWall, kBottom };

// The nearest point of one face patch to the meridian point (rho, z), and its distance.
struct PatchFoot {
  double rho = 0;
  double z = 0;
  double distance = 0;
};

PatchFoot NearestOnPatch(const HoleModel& hole, HoleFace face, double rho, double z) {
  PatchFoot f;
  switch (face) {
    case HoleFace::kTop: f.rho = std::max(rho, hole.top_radius), f.z = 0; break;
    case HoleFace::kWall: f.rho = hole.radius, f.z = std::clamp(z, -hole.depth, -hole.drop); break;
    case HoleFace::kBottom: f.rho = std::min(rho, hole.radius), f.z = -hole.depth; break;
    case HoleFace::kChamfer: {
      const double dx = hole.top_radius - hole.radius, dz = hole.drop;
      const double t = std::clamp(
          ((rho - hole.radius) * dx + (z + hole.drop) * dz) / (dx * dx + dz * dz), 0.0, 1.0);
      f.rho = hole.radius + t * dx, f.z = -hole.drop + t * dz;
      break;
    }
  }
  f.distance = Hypot(rho - f.rho, z - f.z);
  return f;
}

// Whether the foot of the meridian point (rho, z) on the face's surface lies on the face.
bool InStrip(const HoleModel& hole, HoleFace face, double rho, double z) {
  constexpr double tol = kBoundaryTolerance;
  switch (face) {
    case HoleFace::kTop: return rho >= hole.top_radius - tol;
    case HoleFace::kBottom: return rho <= hole.radius + tol;
    case HoleFace::kWall: return z >= -hole.depth - tol && z <= -hole.drop + tol;
    case HoleFace::kChamfer: {
      // Position of the foot along the face, from the bore edge up to the chamfer edge.
      const double along = (rho - hole.radius) * hole.cos_alpha + (z + hole.drop) * hole.sin_alpha;
      return along >= -tol && along <= hole.face_length + tol;
    }
  }
  return false;
}

const char* FaceName(HoleFace face) {
  switch (face) {
    case HoleFace::kTop: return kHoleTop;
    case HoleFace::kChamfer: return kHoleChamfer;
    case HoleFace::kWall: return kHoleWall;
    case HoleFace::kBottom: return kHoleBottom;
  }
  return "";
}

// Whether the meridian point (rho, z) is inside the hole part (strictly).
bool InsideHolePart(const HoleModel& hole, double rho, double z) {
  if (!(z < 0)) return false;
  if (z < -hole.depth) return true;
  const double bore =
      z <= -hole.drop ? hole.radius : hole.radius + hole.chamfer * (z + hole.drop) / hole.drop;
  return rho > bore;
}

// Adds the contact of rim point q with a hole face, given the gap and unit normal of the
// face's surface at q (plane, cylinder or cone: exact where q's foot lies on the face).
// In free space the point counts when its foot lies on the face. Inside the hole part it is
// pushed out the nearest way: through this face if it is the nearest, else through the
// nearest point of the hole's surface if that is at least half as deep (the point is near the
// edge between the two faces, where the other face's own search has no minimum), or through
// the corner circle for a rim buried under the bottom corner. A candidate far deeper under its
// own face than under another belongs to the other face's search and is dropped.
void AddRimFaceContact(const Query& query, HoleFace face, const Vector3d& q, double gap,
                       const Vector3d& n, const char* rim_name, std::vector<ContactPoint>* out) {
  if (!(gap < query.margin)) return;
  const HoleModel& hole = query.hole;
  const double rho = q.head<2>().norm();
  const bool in_strip = InStrip(hole, face, rho, q.z());
  const auto add_own = [&] {
    out->push_back(MakeContact(q - gap * n, n, gap, rim_name, FaceName(face), false));
  };
  if (gap >= 0 || !InsideHolePart(hole, rho, q.z())) {
    // Outside the hole part a negative gap is rounding on the face, or the face's surface
    // extended beyond the face (the top plane over the bore), which is no contact.
    if (in_strip && gap >= -kBoundaryTolerance) add_own();
    return;
  }
  HoleFace nearest = face;
  PatchFoot best = NearestOnPatch(hole, face, rho, q.z());
  for (const HoleFace other :
       {HoleFace::kTop, HoleFace::kChamfer, HoleFace::kWall, HoleFace::kBottom}) {
    if (other == face || (other == HoleFace::kChamfer && !hole.chamfered)) continue;
    const PatchFoot foot = NearestOnPatch(hole, other, rho, q.z());
    if (foot.distance < best.distance - kBoundaryTolerance) nearest = other, best = foot;
  }
  if (nearest == face && in_strip) {
    add_own();
    return;
  }
  if (nearest != face && !(in_strip && -gap <= kNearEdgeRatio * best.distance)) return;
  const Vector3d radial = rho > 0 ? Vector3d(q.x() / rho, q.y() / rho, 0) : Vector3d::UnitX();
  const Vector3d p(best.rho * radial.x(), best.rho * radial.y(), best.z);
  const double depth = (p - q).norm();
  if (!(depth > 0)) return;
  out->push_back(MakeContact(p, (p - q) / depth, -depth, rim_name, FaceName(nearest), false));
}

// ---- Rim against the hole faces --------------------------------------------------------

// The bottom (z = -depth) or top (z = 0) plane: the rim's lowest point, or its arc over the
// face when the rim is level.
void AddRimPlaneContacts(const Query& query, const Rim& rim, HoleFace face,
                         std::vector<ContactPoint>* out) {
  const HoleModel& hole = query.hole;
  const double r = query.peg.radius;
  const double plane_z = face == HoleFace::kTop ? 0.0 : -hole.depth;
  const double zc = r * query.peg.u.z(), zs = r * query.peg.v.z();
  const double spread = Hypot(zc, zs);
  if (rim.centre.z() - spread - plane_z >= query.margin) return;
  const double rho_c = rim.centre.head<2>().norm();
  if (face == HoleFace::kTop && rho_c + r < hole.top_radius - kBoundaryTolerance) return;
  // Off the bottom face entirely, the rim only matters when it is under the bottom corner.
  if (face == HoleFace::kBottom && rho_c - r > hole.radius + kBoundaryTolerance &&
      rim.centre.z() - spread >= -hole.depth) {
    return;
  }

  Angles angles;
  if (spread > kFlatTolerance) {
    angles = {std::atan2(-zs, -zc)};  // the lowest rim point
  } else {
    // Level rim: the arc of it over the face, from |q_xy|^2 = p0 + m cos(psi - psi_c).
    const Trig2 t = RimRadiusSquared(query.peg, rim);
    const double m = Hypot(t.a1, t.b1);
    const double psi_c = std::atan2(t.b1, t.a1);
    const double inf = std::numeric_limits<double>::infinity();
    if (face == HoleFace::kTop) {
      const double excess = hole.top_radius * hole.top_radius - t.p0;
      angles = SpreadOverArc(psi_c, m > 0 ? excess / m : (excess > 0 ? inf : -inf));
    } else {
      const double excess = t.p0 - hole.radius * hole.radius;
      angles = SpreadOverArc(psi_c + kPi, m > 0 ? excess / m : (excess > 0 ? inf : -inf));
    }
  }
  for (double psi : angles) {
    const Vector3d q = RimPoint(query.peg, rim, psi);
    AddRimFaceContact(query, face, q, q.z() - plane_z, Vector3d::UnitZ(), rim.name, out);
  }
}

// Unit vector from the rim point toward the hole axis, horizontal.
Vector3d Inward(const Vector3d& q, double rho) {
  if (rho > 0) return Vector3d(-q.x() / rho, -q.y() / rho, 0);
  return -Vector3d::UnitX();  // on the axis: any direction; such a point is far from a wall
}

void AddRimWallContacts(const Query& query, const Rim& rim, std::vector<ContactPoint>* out) {
  const HoleModel& hole = query.hole;
  const double r = query.peg.radius;
  const double z_spread = r * Hypot(query.peg.u.z(), query.peg.v.z());
  // Above the bore there is no wall; a rim wholly below it can still be under the bottom
  // corner (AddRimFaceContact), so only the radial bound culls there.
  if (rim.centre.z() - z_spread > -hole.drop + kBoundaryTolerance) return;
  if (rim.centre.head<2>().norm() + r <= hole.radius - query.margin) return;

  const Trig2 t = RimRadiusSquared(query.peg, rim);
  Angles angles;
  if (t.Spread() <= kFlatTolerance * std::sqrt(t.p0)) {
    angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};  // centred, level: the rim is a ring on the wall
  } else {
    angles = FindTrig2Extrema(t.a1, t.b1, t.a2, t.b2, /*want_max=*/true);
  }
  for (double psi : angles) {
    const Vector3d q = RimPoint(query.peg, rim, psi);
    const double rho = q.head<2>().norm();
    AddRimFaceContact(query, HoleFace::kWall, q, hole.radius - rho, Inward(q, rho), rim.name, out);
  }
}

void AddRimChamferContacts(const Query& query, const Rim& rim, std::vector<ContactPoint>* out) {
  const HoleModel& hole = query.hole;
  const double r = query.peg.radius;
  const double sa = hole.sin_alpha, ca = hole.cos_alpha;
  const double zc = r * query.peg.u.z(), zs = r * query.peg.v.z();
  const double z_spread = Hypot(zc, zs);
  const double rho_c = rim.centre.head<2>().norm();
  const double rho_lo = std::max(rho_c - r, 0.0), rho_hi = rho_c + r;
  const double z_lo = rim.centre.z() - z_spread, z_hi = rim.centre.z() + z_spread;
  // Lower bound of the gap over the rim, and the range of the foot along the face.
  if (ca * (z_lo + hole.drop) - sa * (rho_hi - hole.radius) >= query.margin) return;
  const double along_lo = (rho_lo - hole.radius) * ca + (z_lo + hole.drop) * sa;
  const double along_hi = (rho_hi - hole.radius) * ca + (z_hi + hole.drop) * sa;
  if (along_hi < -kBoundaryTolerance || along_lo > hole.face_length + kBoundaryTolerance) return;

  const Trig2 t = RimRadiusSquared(query.peg, rim);
  const double z0 = rim.centre.z();
  const auto gap_at = [&](double cs, double sn) {
    const double c2 = cs * cs - sn * sn, s2 = 2 * sn * cs;
    const double p = t.p0 + t.a1 * cs + t.b1 * sn + t.a2 * c2 + t.b2 * s2;
    const double p1 = -t.a1 * sn + t.b1 * cs - 2 * t.a2 * s2 + 2 * t.b2 * c2;
    const double p2 = -t.a1 * cs - t.b1 * sn - 4 * t.a2 * c2 - 4 * t.b2 * s2;
    const double rho = std::sqrt(std::max(p, std::numeric_limits<double>::min()));
    const double z = z0 + zc * cs + zs * sn;
    const double z1 = -zc * sn + zs * cs, z2 = -zc * cs - zs * sn;
    Sample s;
    s.gap = ca * (z + hole.drop) - sa * (rho - hole.radius);
    s.d1 = ca * z1 - sa * p1 / (2 * rho);
    s.d2 = ca * z2 - sa * (p2 / (2 * rho) - p1 * p1 / (4 * rho * rho * rho));
    return s;
  };
  Angles angles;
  if (!FindMinimaSampled(gap_at, &angles)) angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};
  for (double psi : angles) {
    const Vector3d q = RimPoint(query.peg, rim, psi);
    const double rho = q.head<2>().norm();
    const double gap = ca * (q.z() + hole.drop) - sa * (rho - hole.radius);
    const Vector3d in = Inward(q, rho);
    AddRimFaceContact(query, HoleFace::kChamfer, q, gap, Vector3d(sa * in.x(), sa * in.y(), ca),
                      rim.name, out);
  }
}

HoleModel MakeHoleModel(const geometry::Hole& hole) {
  HoleModel m;
  m.radius = hole.radius;
  m.depth = hole.depth;
  m.chamfered = hole.chamfer > 0;
  if (m.chamfered) {
    m.chamfer = hole.chamfer;
    m.sin_alpha = std::sin(hole.chamfer_angle);
    m.cos_alpha = std::cos(hole.chamfer_angle);
    m.drop = hole.chamfer * std::tan(hole.chamfer_angle);
    m.face_length = hole.chamfer / m.cos_alpha;
  }
  m.top_radius = hole.radius + m.chamfer;
  return m;
}

void CheckParts(const geometry::Peg& peg, const geometry::Hole& hole) {
  if (peg.shape != geometry::PegShape::kCylinder || hole.shape != geometry::HoleShape::kRound) {
    throw std::invalid_argument(
        "FindRoundHoleContacts: needs a cylinder peg and a round hole, got a " +
        std::string(geometry::ToString(peg.shape)) + " peg and a " +
        std::string(geometry::ToString(hole.shape)) + " hole");
  }
  if (!(peg.radius > 0 && peg.length > 0 && std::isfinite(peg.radius) &&
        std::isfinite(peg.length))) {
    throw std::invalid_argument("FindRoundHoleContacts: peg radius and length must be > 0");
  }
  if (!(hole.radius > 0 && hole.depth > 0 && std::isfinite(hole.radius) &&
        std::isfinite(hole.depth))) {
    throw std::invalid_argument("FindRoundHoleContacts: hole radius and depth must be > 0");
  }
  if (!(hole.chamfer >= 0 && std::isfinite(hole.chamfer))) {
    throw std::invalid_argument("FindRoundHoleContacts: hole chamfer must be >= 0");
  }
  if (hole.chamfer > 0) {
    if (!(hole.chamfer_angle > 0 && hole.chamfer_angle < kPi / 2)) {
      throw std::invalid_argument("FindRoundHoleContacts: chamfer angle must be in (0, pi/2)");
    }
    if (!(hole.chamfer * std::tan(hole.chamfer_angle) < hole.depth)) {
      throw std::invalid_argument("FindRoundHoleContacts: the chamfer is as deep as the hole");
    }
  }
}

}  // namespace

std::vector<ContactPoint> FindRoundHoleContacts(const geometry::Peg& peg,
                                                const geometry::Hole& hole,
                                                const Eigen::Isometry3d& X_HP, double margin) {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  FM_DEMAND(std::isfinite(margin) && margin >= 0, "margin must be >= 0 and finite");
  CheckParts(peg, hole);

  Query query;
  query.hole = MakeHoleModel(hole);
  query.margin = margin;
  query.peg = MakePegModel(peg.radius, peg.length, X_HP);

  std::vector<ContactPoint> contacts;
  // The hole part lies in z <= 0: a peg whose lowest point is a margin above has no contact.
  const PegModel& p = query.peg;
  const double lowest =
      std::min(p.c.z(), p.c.z() + p.length * p.a.z()) - p.radius * Hypot(p.a.x(), p.a.y());
  if (lowest >= margin) return contacts;
  contacts.reserve(8);  // a three-point state with a ring or two fits without reallocation

  const Rim rims[] = {{p.c, kPegRimBottom}, {p.c + p.length * p.a, kPegRimTop}};
  for (const Rim& rim : rims) {
    AddRimPlaneContacts(query, rim, HoleFace::kTop, &contacts);
    AddRimPlaneContacts(query, rim, HoleFace::kBottom, &contacts);
    AddRimWallContacts(query, rim, &contacts);
    if (query.hole.chamfered) AddRimChamferContacts(query, rim, &contacts);
  }
  AddEdgeContacts(query.peg, query.margin, {query.hole.radius, -query.hole.drop, kHoleEdgeMouth},
                  &contacts);
  if (query.hole.chamfered) {
    AddEdgeContacts(query.peg, query.margin, {query.hole.top_radius, 0.0, kHoleEdgeChamfer},
                    &contacts);
  }
  // One contact found twice (two candidates of one feature pair that meet at one point,
  // such as a rim point that is both the lowest and the outermost, pushed out the same way).
  RemoveDuplicateContacts(&contacts);
  SortContacts(contacts);
  return contacts;
}

}  // namespace finemotion::contact
