// Exact contacts of a box peg (square section) with a square hole, in the hole frame H.
//
// Both parts are polyhedra: the peg convex (8 vertices, 12 edges, 6 faces), the hole part not
// (the top surface z = 0 outside the mouth square of half-width T = R + w, the four chamfer
// trapezoids from half-width T at z = 0 down to R at z = -h_c, h_c = w tan(alpha), the four
// walls down to z = -depth and the bottom). Every local minimum of the distance between a
// convex polyhedron and a polyhedral surface is one of these feature pairs:
//
//   (A) a peg vertex against a hole face (the normal is the face's), where no peg edge from
//       the vertex descends toward the face (the face's normal lies in the vertex's cone);
//   (B) a peg edge against a CONVEX hole edge: the mouth edges (wall / top, or wall / chamfer)
//       and, with a chamfer, the chamfer edges (chamfer / top). The common perpendicular of
//       the two lines, where it meets both segments and lies in both edges' normal cones
//       (normal_on_peg = true: it depends on the peg's faces as much as on the hole's);
//   (C) a peg vertex against a convex hole edge, where the direction from the edge to the
//       vertex lies in the edge's normal cone (beyond both faces' prisms) and in the
//       vertex's (normal_on_peg = true).
//
// Why nothing else is a candidate:
//   * Concave hole edges (the bore's vertical corners, the bottom edges, the chamfer's
//     diagonals): near such an edge the free space is the intersection of the two faces' free
//     half-spaces, a convex wedge, and the distance from a point in it to the material is the
//     smaller of its distances to the two planes. The foot on the nearer plane lies on that
//     plane's face (for unit normals n1, n2 and plane distances s1 <= s2, the foot on plane 1
//     has s2 - s1 (n1 . n2) >= 0 on the other side), so pairs (A) cover every minimum there.
//   * Hole vertices: the bottom corners are concave (as above). The mouth corners, the
//     chamfer corners and the corners where the bore meets the chamfer are saddles: the
//     material's tangent cone there contains both horizontal edge lines through the corner
//     in both directions, so a direction from the corner to a nearest peg point must be
//     perpendicular to both, i.e. vertical (at the bore / chamfer corners not even that: the
//     wall below and the chamfer above leave no direction at all). A peg point straight
//     above a corner is also straight above the top face's boundary, which (A) and (B)
//     include with their boundary slack; a peg face resting level on z = 0 over the corner
//     has the corner as a reflex vertex of the overlap polygon, never a spanning point.
//   * A hole edge against a peg face, a peg edge against a hole face, face against face:
//     the distance over such a pair is linear along it, so its minimum lies at a boundary,
//     which is one of the pairs above. When it is constant (parallel features) the contact
//     is a segment or polygon, and the same pairs report exactly its spanning points: a
//     peg face flat on a hole face gives the peg's vertices over the face (A) and the
//     crossings of the peg's edges with the face's convex boundary edges (B); a peg edge
//     along a face its two vertices (A); a peg edge parallel to a hole edge the two ends of
//     their overlap (B, parallel branch). contact_state then classifies line / face.
//
// Feature names. Peg features are named in the peg frame P by the signs of their outward
// directions: vertices "peg.corner.bottom.+x+y" (bottom: z = 0, top: z = L), edges
// "peg.edge.bottom.+x" (the bottom edge on the +x side, along y), "peg.edge.top.-y",
// "peg.edge.side.+x-y" (the vertical edge between sides +x and -y), faces "peg.face.bottom",
// "peg.face.top", "peg.side.+x". Hole features are named in H: "hole.wall.+x" (the wall at
// x = +R), "hole.chamfer.-y", "hole.edge.mouth.+y" (the bore's top edge on the +y side, wall /
// top or wall / chamfer), "hole.edge.chamfer.-x" (chamfer / top), "hole.bottom", "hole.top".
//
// Penetration (gap < 0) is the nearest way out, never the far side: a peg vertex inside the
// hole part is reported once, against the face whose polygon is nearest (its normal pointing
// from that nearest surface point to the vertex's way out; under a concave edge it is the
// direction to the edge); an edge pair with a negative separation counts only where the parts
// overlap (its peg point inside the material or its hole point inside the peg) and when it is
// at most kNearEdgeRatio times deeper than every vertex of either edge that lies inside the other
// part (else the pair is the far side of a slab the vertices already report, such as a peg
// bottom edge seen through the wall from the mouth edge). Every value is finite.
//
// Accuracy: every gap is evaluated from the contact geometry in closed form (plane distances,
// the separation of two lines along their common unit normal, the distance from a point to a
// line) on coordinates of 1e-2 m: exact to rounding (~1e-17 m). The location along nearly
// parallel edges is ill-conditioned (error ~ eps |x| / sin^2 of their angle), but there the
// gap is flat along the contact, so the gap stays exact.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "contact/analytic_contact.h"
#include "contact/convex_penetration.h"
#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

using Eigen::Vector3d;

// A vertex this close (m) to a surface is on it; it is also the slack on the boundaries of
// faces and segments, so that a contact exactly on a boundary belongs to both sides. Far
// below any physical length, far above the ~1e-17 m rounding of centimetre coordinates.
constexpr double kBoundaryTolerance = 1e-12;
// Slack (a cosine) on the normal-cone tests: a direction on a cone's boundary (a peg side
// flush with a wall seen from the mouth edge) is in both neighbouring cones.
constexpr double kConeSlack = 1e-12;
// A direction taken from the difference of two points a distance d apart is known to
// kPositionRounding / d (coordinates of 1e-2 m round to ~2e-18 m; the rim searches locate
// their points to ~1e-17 m): the cone tests of such directions widen by that.
constexpr double kPositionRounding = 1e-16;
double SlackAt(double distance) { return kConeSlack + kPositionRounding / distance; }
// Two edges whose directions have a sine below this are parallel: their common normal is
// undefined and their contact is the overlap of the two segments, reported by its ends. At
// 1e-12 the gap varies by under 1e-13 m along a 0.1 m overlap.
constexpr double kParallelSine = 1e-12;
// A penetrating edge pair deeper than this factor times the depth of a vertex of either edge
// inside the other part is that slab's far side (see the header).
constexpr double kNearEdgeRatio = 2;
// Contacts of one peg feature this close (m) in position and normal (unit) are the same one
// found from two pairs (a vertex on a face boundary seen from the face and from the edge).
constexpr double kSameContact = 1e-12;

const std::array<const char*, 4> kSideSuffix = {"+x", "+y", "-x", "-y"};

ContactPoint MakeContact(const Vector3d& p_HC, const Vector3d& nhat_H, double gap,
                         std::string peg_feature, std::string hole_feature, bool normal_on_peg) {
  ContactPoint contact;
  contact.p_HC = p_HC;
  contact.nhat_H = nhat_H;
  contact.gap = gap;
  contact.peg_feature = std::move(peg_feature);
  contact.hole_feature = std::move(hole_feature);
  contact.normal_on_peg = normal_on_peg;
  return contact;
}

// ---- The hole part --------------------------------------------------------------------

// A hole face: a plane with the free-space normal n, and either a convex polygon (walls,
// chamfers, bottom) or the top surface (the plane z = 0 outside the mouth square).
struct HoleFace {
  std::string name;
  Vector3d n = Vector3d::UnitZ();
  std::vector<Vector3d> polygon;  // counter-clockwise seen from the free side; empty: top
};

// A convex hole edge: a + s t for s in [0, length], between two faces of free-space normals
// n1, n2; b1, b2 point from the edge into each face (perpendicular to t).
struct HoleEdge {
  std::string name;
  Vector3d a = Vector3d::Zero();
  Vector3d t = Vector3d::UnitX();
  double length = 0;
  Vector3d n1, n2, b1, b2;
};

struct SquareHole {
  double R = 0;      // bore half-width
  double depth = 0;  // bottom at z = -depth
  double w = 0;      // chamfer width
  double h = 0;      // chamfer drop w tan(alpha): the wall starts at z = -h
  double T = 0;      // R + w: the top surface starts there
  std::vector<HoleFace> faces;
  std::vector<HoleEdge> edges;
};

// Point (along, across, z) in side s's frame: along its outward horizontal direction d,
// across t = z x d.
Vector3d SideDirection(int s) {
  constexpr std::array<std::array<double, 2>, 4> kD = {{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};
  return Vector3d(kD[s][0], kD[s][1], 0);
}
Vector3d SidePoint(int s, double along, double across, double z) {
  const Vector3d d = SideDirection(s);
  const Vector3d t(-d.y(), d.x(), 0);
  return along * d + across * t + Vector3d(0, 0, z);
}

// Orders a convex polygon counter-clockwise about n.
std::vector<Vector3d> Oriented(std::vector<Vector3d> polygon, const Vector3d& n) {
  if ((polygon[1] - polygon[0]).cross(polygon[2] - polygon[1]).dot(n) < 0) {
    std::reverse(polygon.begin(), polygon.end());
  }
  return polygon;
}

SquareHole MakeSquareHole(const geometry::Hole& hole) {
  SquareHole m;
  m.R = hole.radius;
  m.depth = hole.depth;
  const bool chamfered = hole.chamfer > 0;
  m.w = chamfered ? hole.chamfer : 0.0;
  m.h = chamfered ? hole.chamfer * std::tan(hole.chamfer_angle) : 0.0;
  m.T = m.R + m.w;
  const double sa = chamfered ? std::sin(hole.chamfer_angle) : 0.0;
  const double ca = chamfered ? std::cos(hole.chamfer_angle) : 1.0;
  const double R = m.R, T = m.T, D = m.depth, h = m.h;
  const Vector3d up = Vector3d::UnitZ();

  m.faces.push_back({"hole.top", up, {}});
  m.faces.push_back({"hole.bottom", up,
                     Oriented({Vector3d(R, R, -D), Vector3d(-R, R, -D), Vector3d(-R, -R, -D),
                               Vector3d(R, -R, -D)},
                              up)});
  for (int s = 0; s < 4; ++s) {
    const std::string side = kSideSuffix[s];
    const Vector3d d = SideDirection(s);
    const Vector3d t(-d.y(), d.x(), 0);
    const Vector3d wall_n = -d;
    m.faces.push_back({"hole.wall." + side, wall_n,
                       Oriented({SidePoint(s, R, -R, -D), SidePoint(s, R, R, -D),
                                 SidePoint(s, R, R, -h), SidePoint(s, R, -R, -h)},
                                wall_n)});
    const Vector3d chamfer_n = -sa * d + ca * up;
    if (chamfered) {
      m.faces.push_back({"hole.chamfer." + side, chamfer_n,
                         Oriented({SidePoint(s, R, -R, -h), SidePoint(s, R, R, -h),
                                   SidePoint(s, T, T, 0), SidePoint(s, T, -T, 0)},
                                  chamfer_n)});
    }
    // The mouth edge: the wall below, the top or the chamfer above.
    HoleEdge mouth;
    mouth.name = "hole.edge.mouth." + side;
    mouth.a = SidePoint(s, R, -R, -h);
    mouth.t = t;
    mouth.length = 2 * R;
    mouth.n1 = wall_n;
    mouth.b1 = -up;
    mouth.n2 = chamfered ? chamfer_n : up;
    mouth.b2 = chamfered ? Vector3d(ca * d + sa * up) : d;
    m.edges.push_back(mouth);
    if (chamfered) {
      HoleEdge edge;
      edge.name = "hole.edge.chamfer." + side;
      edge.a = SidePoint(s, T, -T, 0);
      edge.t = t;
      edge.length = 2 * T;
      edge.n1 = chamfer_n;
      edge.b1 = -(ca * d + sa * up);
      edge.n2 = up;
      edge.b2 = d;
      m.edges.push_back(edge);
    }
  }
  return m;
}

// Whether q lies strictly inside the hole part's material.
bool InsideMaterial(const SquareHole& hole, const Vector3d& q) {
  if (!(q.z() < 0)) return false;
  if (q.z() < -hole.depth) return true;
  const double half = q.z() <= -hole.h ? hole.R : hole.R + hole.w * (q.z() + hole.h) / hole.h;
  return std::max(std::abs(q.x()), std::abs(q.y())) > half;
}

// Whether a point f on the face's plane lies on the face (to the slack).
bool OnFace(const SquareHole& hole, const HoleFace& face, const Vector3d& f) {
  if (face.polygon.empty()) {
    return std::max(std::abs(f.x()), std::abs(f.y())) >= hole.T - kBoundaryTolerance;
  }
  const std::size_t n = face.polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3d& a = face.polygon[i];
    const Vector3d e = face.polygon[(i + 1) % n] - a;
    // Signed distance of f from the edge's line, inward positive.
    const double inward = face.n.cross(e).dot(f - a) / e.norm();
    if (inward < -kBoundaryTolerance) return false;
  }
  return true;
}

Vector3d ClosestOnSegment(const Vector3d& a, const Vector3d& b, const Vector3d& q) {
  const Vector3d e = b - a;
  const double s = std::clamp((q - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return a + s * e;
}

// The point of the face nearest to q.
Vector3d NearestOnFace(const SquareHole& hole, const HoleFace& face, const Vector3d& q) {
  if (face.polygon.empty()) {
    const double ax = std::abs(q.x()), ay = std::abs(q.y());
    if (std::max(ax, ay) >= hole.T) return Vector3d(q.x(), q.y(), 0);
    // Over the mouth: out to the nearer side of the square.
    return hole.T - ax <= hole.T - ay ? Vector3d(std::copysign(hole.T, q.x()), q.y(), 0)
                                      : Vector3d(q.x(), std::copysign(hole.T, q.y()), 0);
  }
  const Vector3d foot = q - face.n.dot(q - face.polygon[0]) * face.n;
  if (OnFace(hole, face, foot)) return foot;
  Vector3d best = face.polygon[0];
  const std::size_t n = face.polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3d p = ClosestOnSegment(face.polygon[i], face.polygon[(i + 1) % n], q);
    if ((p - q).squaredNorm() < (best - q).squaredNorm()) best = p;
  }
  return best;
}

// Gap of q above the face's plane (free side positive).
double PlaneGap(const HoleFace& face, const Vector3d& q) {
  return face.polygon.empty() ? q.z() : face.n.dot(q - face.polygon[0]);
}

struct WayOut {
  std::size_t face = 0;
  Vector3d point = Vector3d::Zero();
  double depth = 0;
};

// For q inside the material: the nearest point of the hole part's surface.
WayOut NearestWayOut(const SquareHole& hole, const Vector3d& q) {
  WayOut best;
  best.depth = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < hole.faces.size(); ++k) {
    const Vector3d p = NearestOnFace(hole, hole.faces[k], q);
    // Through the face itself the depth is its plane distance, exact; else the distance.
    const double depth = (p - q).norm();
    if (depth < best.depth - kBoundaryTolerance) best = {k, p, depth};
  }
  return best;
}

// ---- The peg ----------------------------------------------------------------------------

struct PegVertex {
  Vector3d p;
  std::array<Vector3d, 3> into;  // unit edge directions from the vertex into the peg
  std::string name;
};

struct PegEdge {
  Vector3d p0;
  Vector3d g;  // unit
  double length = 0;
  Vector3d m1, m2, c1, c2;  // outward face normals; from the edge into each face
  std::array<int, 2> ends{};
  std::string name;
};

struct BoxPeg {
  Vector3d c, u, v, a;  // bottom centre and axes, in H
  double r = 0, L = 0;
  std::array<PegVertex, 8> vertices;
  std::array<PegEdge, 12> edges;
};

std::string Sign(double s) { return s > 0 ? "+" : "-"; }

BoxPeg MakeBoxPeg(const geometry::Peg& peg, const Eigen::Isometry3d& X_HP) {
  BoxPeg b;
  b.c = X_HP.translation();
  b.u = X_HP.linear().col(0);
  b.v = X_HP.linear().col(1);
  b.a = X_HP.linear().col(2);
  b.r = peg.radius;
  b.L = peg.length;
  const double r = b.r, L = b.L;
  const auto index = [](int ix, int iy, int k) { return ix + 2 * iy + 4 * k; };
  for (int k = 0; k < 2; ++k) {
    for (int iy = 0; iy < 2; ++iy) {
      for (int ix = 0; ix < 2; ++ix) {
        const double sx = ix ? 1.0 : -1.0, sy = iy ? 1.0 : -1.0;
        PegVertex& vx = b.vertices[index(ix, iy, k)];
        vx.p = b.c + (sx * r) * b.u + (sy * r) * b.v + (k ? L : 0.0) * b.a;
        vx.into = {-sx * b.u, -sy * b.v, k ? Vector3d(-b.a) : b.a};
        vx.name =
            std::string("peg.corner.") + (k ? "top." : "bottom.") + Sign(sx) + "x" + Sign(sy) + "y";
      }
    }
  }
  int e = 0;
  for (int k = 0; k < 2; ++k) {
    const Vector3d cap = k ? b.a : Vector3d(-b.a);  // the cap face's outward normal
    const std::string level = k ? "top." : "bottom.";
    for (int i = 0; i < 2; ++i) {
      const double s = i ? 1.0 : -1.0;
      // Along y on the x side s.
      PegEdge& ey = b.edges[e++];
      ey.ends = {index(i, 0, k), index(i, 1, k)};
      ey.g = b.v;
      ey.m1 = s * b.u, ey.c1 = -cap;
      ey.m2 = cap, ey.c2 = -s * b.u;
      ey.name = "peg.edge." + level + Sign(s) + "x";
      // Along x on the y side s.
      PegEdge& ex = b.edges[e++];
      ex.ends = {index(0, i, k), index(1, i, k)};
      ex.g = b.u;
      ex.m1 = s * b.v, ex.c1 = -cap;
      ex.m2 = cap, ex.c2 = -s * b.v;
      ex.name = "peg.edge." + level + Sign(s) + "y";
    }
  }
  for (int iy = 0; iy < 2; ++iy) {
    for (int ix = 0; ix < 2; ++ix) {
      const double sx = ix ? 1.0 : -1.0, sy = iy ? 1.0 : -1.0;
      PegEdge& ez = b.edges[e++];
      ez.ends = {index(ix, iy, 0), index(ix, iy, 1)};
      ez.g = b.a;
      ez.m1 = sx * b.u, ez.c1 = -sy * b.v;
      ez.m2 = sy * b.v, ez.c2 = -sx * b.u;
      ez.name = "peg.edge.side." + Sign(sx) + "x" + Sign(sy) + "y";
    }
  }
  for (PegEdge& edge : b.edges) {
    edge.p0 = b.vertices[edge.ends[0]].p;
    // The length from the part's dimensions, not from subtracting the two vertices.
    edge.length = edge.g == b.a ? L : 2 * r;
  }
  return b;
}

// Depth of q inside the peg (distance to its nearest face), or nothing if q is not inside.
std::optional<double> DepthInPeg(const BoxPeg& peg, const Vector3d& q) {
  const Vector3d d = q - peg.c;
  const double x = d.dot(peg.u), y = d.dot(peg.v), z = d.dot(peg.a);
  const double depth = std::min({peg.r - std::abs(x), peg.r - std::abs(y), z, peg.L - z});
  if (!(depth > 0)) return std::nullopt;
  return depth;
}

// Closed versions of the inside tests, to kBoundaryTolerance: a flush penetration has its
// points on both parts' boundaries.
bool InOrOnMaterial(const SquareHole& hole, const Vector3d& q) {
  constexpr double tol = kBoundaryTolerance;
  if (!(q.z() < tol)) return false;
  if (q.z() < -hole.depth + tol) return true;
  const double z = std::min(q.z(), 0.0);
  const double half = z <= -hole.h ? hole.R : hole.R + hole.w * (z + hole.h) / hole.h;
  return std::max(std::abs(q.x()), std::abs(q.y())) > half - tol;
}
bool InOrOnPeg(const BoxPeg& peg, const Vector3d& q) {
  const Vector3d d = q - peg.c;
  const double x = d.dot(peg.u), y = d.dot(peg.v), z = d.dot(peg.a);
  return std::min({peg.r - std::abs(x), peg.r - std::abs(y), z, peg.L - z}) > -kBoundaryTolerance;
}

// Whether the direction m (unit) pointing out of the peg lies in the edge's normal cone.
bool InPegEdgeCone(const PegEdge& e, const Vector3d& m, double slack = kConeSlack) {
  return m.dot(e.c1) <= slack && m.dot(e.c2) <= slack && m.dot(e.m1 + e.m2) > 0;
}
// Whether n (unit, pointing out of the hole part) lies in the hole edge's normal cone.
bool InHoleEdgeCone(const HoleEdge& e, const Vector3d& n, double slack = kConeSlack) {
  return n.dot(e.b1) <= slack && n.dot(e.b2) <= slack && n.dot(e.n1 + e.n2) > 0;
}
// Whether m (unit, pointing out of the peg) lies in the vertex's normal cone.
bool InVertexCone(const PegVertex& v, const Vector3d& m, double slack = kConeSlack) {
  return std::all_of(v.into.begin(), v.into.end(),
                     [&](const Vector3d& g) { return m.dot(g) <= slack; });
}

struct Query {
  const SquareHole& hole;
  const BoxPeg& peg;
  double margin;
  std::vector<ContactPoint>* out;
};

// (A) Peg vertices against hole faces.
void AddVertexFaceContacts(const Query& q) {
  for (const PegVertex& vertex : q.peg.vertices) {
    const Vector3d& p = vertex.p;
    if (InsideMaterial(q.hole, p)) {
      const WayOut way = NearestWayOut(q.hole, p);
      if (way.depth > kBoundaryTolerance) {
        if (-way.depth < q.margin) {
          const Vector3d n = (way.point - p) / way.depth;
          q.out->push_back(MakeContact(way.point, n, -way.depth, vertex.name,
                                       q.hole.faces[way.face].name, false));
        }
        continue;
      }
      // Within rounding of the surface: the face pairs below, with gaps of about zero.
    }
    for (const HoleFace& face : q.hole.faces) {
      const double gap = PlaneGap(face, p);
      if (!(gap < q.margin) || gap < -kBoundaryTolerance) continue;
      const Vector3d foot = p - gap * face.n;
      // A local minimum only if no peg edge from the vertex descends toward the face (else
      // the minimum lies along that edge: a pair (B), or another vertex).
      if (!OnFace(q.hole, face, foot) || !InVertexCone(vertex, -face.n)) continue;
      q.out->push_back(MakeContact(foot, face.n, gap, vertex.name, face.name, false));
    }
  }
}

// (C) Peg vertices against convex hole edges.
void AddVertexEdgeContacts(const Query& q) {
  for (const PegVertex& vertex : q.peg.vertices) {
    if (InsideMaterial(q.hole, vertex.p)) continue;  // reported by its way out (A)
    for (const HoleEdge& edge : q.hole.edges) {
      const Vector3d w = vertex.p - edge.a;
      const double s = w.dot(edge.t);
      if (s < -kBoundaryTolerance || s > edge.length + kBoundaryTolerance) continue;
      const Vector3d d = w - s * edge.t;
      const double dist = d.norm();
      // On the edge: the two faces' pairs report it (with their normals).
      if (!(dist < q.margin) || dist <= kBoundaryTolerance) continue;
      const Vector3d n = d / dist;
      const double slack = SlackAt(dist);
      if (!InHoleEdgeCone(edge, n, slack) || !InVertexCone(vertex, -n, slack)) continue;
      q.out->push_back(MakeContact(edge.a + s * edge.t, n, dist, vertex.name, edge.name, true));
    }
  }
}

// Depth inside the material of the peg edge's vertices and inside the peg of the hole edge's
// ends, whichever is shallowest (infinity if none is inside). An end on the other part's
// surface (to kBoundaryTolerance) counts as depth 0: a peg flush against a wall, exactly
// touching, has a bottom edge whose line passes 5 mm under the mouth edge's; that pair's
// negative separation is no penetration, and its end on the wall says so.
double ShallowestEndDepth(const Query& q, const PegEdge& pe, const HoleEdge& he) {
  double least = std::numeric_limits<double>::infinity();
  for (const int i : pe.ends) {
    const Vector3d& p = q.peg.vertices[i].p;
    if (InsideMaterial(q.hole, p)) {
      least = std::min(least, NearestWayOut(q.hole, p).depth);
    } else if (InOrOnMaterial(q.hole, p)) {
      least = 0;
    }
  }
  for (const Vector3d& p : {he.a, Vector3d(he.a + he.length * he.t)}) {
    if (const auto depth = DepthInPeg(q.peg, p)) {
      least = std::min(least, *depth);
    } else if (InOrOnPeg(q.peg, p)) {
      least = 0;
    }
  }
  return least;
}

void PushEdgeContact(const Query& q, const PegEdge& pe, const HoleEdge& he, const Vector3d& p_HC,
                     const Vector3d& n, double gap) {
  if (!(gap < q.margin)) return;
  if (gap < 0) {
    // A negative separation is a penetration only where the two parts overlap there: the
    // peg's witness inside the material or the hole edge point inside the peg (two lines can
    // have a negative separation along their common normal far from either part).
    const Vector3d witness = p_HC + gap * n;
    if (!InOrOnMaterial(q.hole, witness) && !InOrOnPeg(q.peg, p_HC)) return;
    if (-gap > kNearEdgeRatio * ShallowestEndDepth(q, pe, he)) return;
  }
  q.out->push_back(MakeContact(p_HC, n, gap, pe.name, he.name, true));
}

// (B) Peg edges against convex hole edges.
void AddEdgeEdgeContacts(const Query& q) {
  for (const PegEdge& pe : q.peg.edges) {
    for (const HoleEdge& he : q.hole.edges) {
      const Vector3d w = pe.p0 - he.a;
      const Vector3d cross = he.t.cross(pe.g);
      const double sine = cross.norm();
      if (sine > kParallelSine) {
        Vector3d n = cross / sine;
        if (n.dot(he.n1 + he.n2) < 0) n = -n;
        if (!InHoleEdgeCone(he, n) || !InPegEdgeCone(pe, -n)) continue;
        const double gap = n.dot(w);  // separation along the common normal: exact
        if (!(gap < q.margin)) continue;
        // Closest points of the two lines: w + s_p g - s_h t is parallel to n.
        const double s_h = w.cross(pe.g).dot(cross) / (sine * sine);
        const double s_p = w.cross(he.t).dot(cross) / (sine * sine);
        constexpr double tol = kBoundaryTolerance;
        if (s_h < -tol || s_h > he.length + tol || s_p < -tol || s_p > pe.length + tol) continue;
        PushEdgeContact(q, pe, he, he.a + std::clamp(s_h, 0.0, he.length) * he.t, n, gap);
        continue;
      }
      // Parallel: the separation perpendicular to the lines, over the overlap of the two
      // segments (as intervals along the hole edge), reported at its two ends.
      const double along = w.dot(he.t);
      const Vector3d perp = w - along * he.t;
      const double dist = perp.norm();
      if (!(dist < q.margin)) continue;
      const double dir = pe.g.dot(he.t) > 0 ? 1.0 : -1.0;
      const double p_lo = std::min(along, along + dir * pe.length);
      const double p_hi = std::max(along, along + dir * pe.length);
      const double lo = std::max(p_lo, 0.0), hi = std::min(p_hi, he.length);
      if (lo > hi + kBoundaryTolerance) continue;
      // Touching lines: the normal is the hole edge's bisector (any in both cones would do).
      Vector3d n = dist > kBoundaryTolerance ? Vector3d(perp / dist)
                                             : Vector3d((he.n1 + he.n2).normalized());
      double gap = dist;
      const double slack = dist > kBoundaryTolerance ? SlackAt(dist) : kConeSlack;
      if (!InHoleEdgeCone(he, n, slack)) {
        // The peg edge behind the hole edge, inside the material: a penetration, out the
        // other way, if that is in the cones.
        n = -n;
        gap = -dist;
        if (!InHoleEdgeCone(he, n, slack)) continue;
      }
      if (!InPegEdgeCone(pe, -n, slack)) continue;
      for (const double s : {lo, std::max(lo, hi)}) {
        PushEdgeContact(q, pe, he, he.a + std::clamp(s, 0.0, he.length) * he.t, n, gap);
      }
    }
  }
}

void CheckParts(const geometry::Peg& peg, const geometry::Hole& hole) {
  if (peg.shape != geometry::PegShape::kBox || hole.shape != geometry::HoleShape::kSquare) {
    throw std::invalid_argument(
        "FindSquareHoleContacts: needs a box peg and a square hole, got a " +
        std::string(geometry::ToString(peg.shape)) + " peg and a " +
        std::string(geometry::ToString(hole.shape)) + " hole");
  }
  if (!(peg.radius > 0 && peg.length > 0 && std::isfinite(peg.radius) &&
        std::isfinite(peg.length))) {
    throw std::invalid_argument(
        "FindSquareHoleContacts: peg half-width and length must be > 0 and finite");
  }
  if (!(hole.radius > 0 && hole.depth > 0 && std::isfinite(hole.radius) &&
        std::isfinite(hole.depth))) {
    throw std::invalid_argument(
        "FindSquareHoleContacts: hole half-width and depth must be > 0 and finite");
  }
  if (!(hole.chamfer >= 0 && std::isfinite(hole.chamfer))) {
    throw std::invalid_argument("FindSquareHoleContacts: hole chamfer must be >= 0 and finite");
  }
  if (hole.chamfer > 0) {
    if (!(hole.chamfer_angle > 0 && hole.chamfer_angle < std::numbers::pi / 2)) {
      throw std::invalid_argument("FindSquareHoleContacts: chamfer angle must be in (0, pi/2) rad");
    }
    if (!(hole.chamfer * std::tan(hole.chamfer_angle) < hole.depth)) {
      throw std::invalid_argument(
          "FindSquareHoleContacts: the chamfer must end above the hole bottom");
    }
  }
}

// ---- Box on a disc plate ------------------------------------------------------------------
//
// The plate: top face z = 0 inside the circle of radius Rp ("base.top"), the cylinder side
// down to z = -D ("base.side"), the bottom face ("base.bottom"); the top rim circle
// ("base.edge.top") is its convex edge facing the peg. Pairs: peg vertices against the three
// faces (A) and against the rim (C); peg edges against the rim (B: the squared distance from
// the rim point e(beta) to the edge's line is a trigonometric polynomial of degree 2, its
// minima bracketed on kPlateSamples samples of its derivative and polished); the rim against
// peg faces (its point farthest along the face's inward normal, in closed form; a level face
// is flat over arcs of the rim, reported by the arcs' midpoints, their ends being pairs (B));
// peg edges against the side (the edge point nearest the axis, closed form). The bottom rim
// is not a candidate: a peg stacked from above reaches it only through the side.

constexpr int kPlateSamples = 64;
// Bracketed Newton stops at this step (rad): a few ulps of 2 pi.
constexpr double kAngleResolution = 1e-15;
constexpr int kMaxIterations = 100;
// A face whose rim distance varies by less than this (m) around the rim is level: the
// contact is an arc. The spread of a 1e-2 m rim under a face tilted by 1e-11 rad.
constexpr double kFlatTolerance = 1e-13;

struct Plate {
  double radius = 0;
  double depth = 0;
};

Vector3d RimPoint(const Plate& plate, double beta) {
  return Vector3d(plate.radius * std::cos(beta), plate.radius * std::sin(beta), 0);
}

bool InsidePlate(const Plate& plate, const Vector3d& q) {
  return q.z() < 0 && q.z() > -plate.depth && q.head<2>().norm() < plate.radius;
}

bool InOrOnPlate(const Plate& plate, const Vector3d& q) {
  constexpr double tol = kBoundaryTolerance;
  return q.z() < tol && q.z() > -plate.depth - tol && q.head<2>().norm() < plate.radius + tol;
}

// Whether n (unit, out of the plate) lies in the rim's normal cone at the rim point whose
// outward radial direction is radial: spanned by radial and +z.
bool InRimCone(const Vector3d& radial, const Vector3d& n, double slack = kConeSlack) {
  return n.dot(radial) >= -slack && n.z() >= -slack;
}

// Bracketed Newton on d1 in [lo, hi] with d1(lo) < 0 < d1(hi); derivs(x) = {d1, d2}.
template <class Derivs>
double SolveBracketed(const Derivs& derivs, double lo, double hi) {
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < kMaxIterations && hi - lo > kAngleResolution; ++i) {
    const auto [d1, d2] = derivs(x);
    if (d1 == 0) return x;
    (d1 < 0 ? lo : hi) = x;
    double next = d2 > 0 ? x - d1 / d2 : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= kAngleResolution) return next;
    x = next;
  }
  return x;
}

// Local minima over a turn of a smooth periodic function given by derivs(x) = {f', f''}:
// sign changes of f' from - to + between samples, and pairs of roots of f' hidden between
// two samples where f'' changes sign (found at the extremum of f').
template <class Derivs>
std::vector<double> PeriodicMinima(const Derivs& derivs) {
  constexpr double kStep = 2 * std::numbers::pi / kPlateSamples;
  std::array<std::array<double, 2>, kPlateSamples + 1> s{};
  for (int i = 0; i <= kPlateSamples; ++i) s[i] = derivs(i * kStep);
  std::vector<double> minima;
  for (int i = 0; i < kPlateSamples; ++i) {
    const double lo = i * kStep, hi = lo + kStep;
    const auto& a = s[i];
    const auto& b = s[i + 1];
    if (a[0] < 0 && b[0] >= 0) {
      minima.push_back(b[0] == 0 ? hi : SolveBracketed(derivs, lo, hi));
      continue;
    }
    if ((a[0] < 0) != (b[0] < 0) || (a[1] < 0) == (b[1] < 0)) continue;
    // f' keeps its sign but has an extremum inside: bisect f'' for it.
    double l = lo, h = hi;
    const bool l_neg = a[1] < 0;
    for (int it = 0; it < kMaxIterations && h - l > kAngleResolution; ++it) {
      const double m = 0.5 * (l + h);
      ((derivs(m)[1] < 0) == l_neg ? l : h) = m;
    }
    const double m = 0.5 * (l + h);
    const double dm = derivs(m)[0];
    if ((dm < 0) == (a[0] < 0)) continue;
    minima.push_back(a[0] < 0 ? SolveBracketed(derivs, lo, m) : SolveBracketed(derivs, m, hi));
  }
  return minima;
}

struct PlateQuery {
  const Plate& plate;
  const BoxPeg& peg;
  double margin;
  std::vector<ContactPoint>* out;
};

// (A) Peg vertices against the top, side and bottom faces.
void AddVertexPlateContacts(const PlateQuery& q) {
  const double Rp = q.plate.radius, D = q.plate.depth;
  for (const PegVertex& vertex : q.peg.vertices) {
    const Vector3d& p = vertex.p;
    const double rho = p.head<2>().norm();
    const Vector3d radial = rho > 0 ? Vector3d(p.x() / rho, p.y() / rho, 0) : Vector3d::UnitX();
    const auto top = [&] {
      return MakeContact(Vector3d(p.x(), p.y(), 0), Vector3d::UnitZ(), p.z(), vertex.name,
                         "base.top", false);
    };
    const auto side = [&] {
      return MakeContact(Vector3d(Rp * radial.x(), Rp * radial.y(), p.z()), radial, rho - Rp,
                         vertex.name, "base.side", false);
    };
    const auto bottom = [&] {
      return MakeContact(Vector3d(p.x(), p.y(), -D), -Vector3d::UnitZ(), -D - p.z(), vertex.name,
                         "base.bottom", false);
    };
    if (InsidePlate(q.plate, p)) {
      // Out the nearest way, through one face.
      const double d_top = -p.z(), d_side = Rp - rho, d_bottom = p.z() + D;
      const double depth = std::min({d_top, d_side, d_bottom});
      if (depth > kBoundaryTolerance) {
        if (-depth < q.margin) {
          q.out->push_back(depth == d_top ? top() : depth == d_side ? side() : bottom());
        }
        continue;
      }
    }
    // Kept where the vertex is a local minimum: its normal cone holds the face's normal.
    constexpr double tol = kBoundaryTolerance;
    const auto keep = [&](const ContactPoint& c) {
      if (c.gap < q.margin && c.gap >= -tol && InVertexCone(vertex, -c.nhat_H)) q.out->push_back(c);
    };
    if (rho <= Rp + tol) {
      keep(top());
      keep(bottom());
    }
    if (p.z() <= tol && p.z() >= -D - tol) keep(side());
  }
}

// (C) Peg vertices against the top rim.
void AddVertexRimContacts(const PlateQuery& q) {
  const double Rp = q.plate.radius;
  for (const PegVertex& vertex : q.peg.vertices) {
    const Vector3d& p = vertex.p;
    const double rho = p.head<2>().norm();
    if (!(rho > 0) || InsidePlate(q.plate, p)) continue;
    const Vector3d radial(p.x() / rho, p.y() / rho, 0);
    const Vector3d e = Rp * radial;
    // (rho - Rp, z) in the meridian: exact parts, no subtraction of the coordinates.
    const double dr = rho - Rp, dz = p.z();
    const double dist = std::hypot(dr, dz);
    if (!(dist < q.margin) || dist <= kBoundaryTolerance) continue;
    const Vector3d n = (dr * radial + Vector3d(0, 0, dz)) / dist;
    const double slack = SlackAt(dist);
    if (!InRimCone(radial, n, slack) || !InVertexCone(vertex, -n, slack)) continue;
    q.out->push_back(MakeContact(e, n, dist, vertex.name, "base.edge.top", true));
  }
}

// Depth inside the plate of the edge's vertices that are in it, the shallowest.
double ShallowestEndDepth(const PlateQuery& q, const PegEdge& pe) {
  double least = std::numeric_limits<double>::infinity();
  for (const int i : pe.ends) {
    const Vector3d& p = q.peg.vertices[i].p;
    if (InsidePlate(q.plate, p)) {
      least = std::min({least, -p.z(), q.plate.radius - p.head<2>().norm(), p.z() + q.plate.depth});
    }
  }
  return least;
}

// (B) Peg edges against the top rim.
void AddEdgeRimContacts(const PlateQuery& q) {
  const double Rp = q.plate.radius;
  for (const PegEdge& pe : q.peg.edges) {
    const Vector3d& p0 = pe.p0;
    const Vector3d& g = pe.g;
    const double k = g.dot(p0);
    // f(beta) = |e - p0|^2 - (g . (e - p0))^2, G = g_x cos + g_y sin: f' and f''.
    const auto derivs = [&](double beta) {
      const double c = std::cos(beta), s = std::sin(beta);
      const double G = g.x() * c + g.y() * s, G1 = -g.x() * s + g.y() * c;
      const double v1 = 2 * Rp * (p0.x() * s - p0.y() * c);
      const double v2 = 2 * Rp * (p0.x() * c + p0.y() * s);
      const double h = Rp * G - k;  // g . (e - p0)
      return std::array<double, 2>{v1 - 2 * h * Rp * G1, v2 - 2 * (Rp * G1 * Rp * G1 - h * Rp * G)};
    };
    for (const double beta : PeriodicMinima(derivs)) {
      const Vector3d e = RimPoint(q.plate, beta);
      const double s = g.dot(e - p0);
      if (s < -kBoundaryTolerance || s > pe.length + kBoundaryTolerance) continue;
      const Vector3d w = (p0 - e) + s * g;  // from the rim point to the edge's nearest point
      const double dist = w.norm();
      const Vector3d radial(std::cos(beta), std::sin(beta), 0);
      Vector3d n;
      double gap = dist;
      if (dist > kBoundaryTolerance) {
        n = w / dist;
        if (!InRimCone(radial, n, SlackAt(dist))) {
          n = -n;  // the edge dips into the plate near the rim
          gap = -dist;
        }
      } else {
        // Touching: the common perpendicular of the rim's tangent and the edge.
        n = Vector3d(-radial.y(), radial.x(), 0).cross(g);
        if (n.norm() <= kParallelSine) continue;  // along the rim's tangent: the faces' case
        n.normalize();
        if (n.dot(radial + Vector3d::UnitZ()) < 0) n = -n;
      }
      const double slack = dist > kBoundaryTolerance ? SlackAt(dist) : kConeSlack;
      if (!(gap < q.margin) || !InRimCone(radial, n, slack) || !InPegEdgeCone(pe, -n, slack)) {
        continue;
      }
      if (gap < 0) {
        const Vector3d witness = e + gap * n;
        if (!InOrOnPlate(q.plate, witness) && !InOrOnPeg(q.peg, e)) continue;
        if (-gap > kNearEdgeRatio * ShallowestEndDepth(q, pe)) continue;
      }
      q.out->push_back(MakeContact(e, n, gap, pe.name, "base.edge.top", true));
    }
  }
}

struct PegFace {
  Vector3d centre, m, axis1, axis2;  // m outward; half extents along the two axes
  double half1 = 0, half2 = 0;
  const char* name;
};

std::array<PegFace, 6> PegFaces(const BoxPeg& b) {
  const Vector3d mid = b.c + 0.5 * b.L * b.a;
  return {{{b.c, -b.a, b.u, b.v, b.r, b.r, "peg.face.bottom"},
           {b.c + b.L * b.a, b.a, b.u, b.v, b.r, b.r, "peg.face.top"},
           {mid + b.r * b.u, b.u, b.v, b.a, b.r, 0.5 * b.L, "peg.side.+x"},
           {mid - b.r * b.u, -b.u, b.v, b.a, b.r, 0.5 * b.L, "peg.side.-x"},
           {mid + b.r * b.v, b.v, b.u, b.a, b.r, 0.5 * b.L, "peg.side.+y"},
           {mid - b.r * b.v, -b.v, b.u, b.a, b.r, 0.5 * b.L, "peg.side.-y"}}};
}

bool OnPegFace(const PegFace& f, const Vector3d& x) {
  const Vector3d d = x - f.centre;
  return std::abs(d.dot(f.axis1)) <= f.half1 + kBoundaryTolerance &&
         std::abs(d.dot(f.axis2)) <= f.half2 + kBoundaryTolerance;
}

// The angles of a level face's arcs of contact: the midpoints of the arcs of the rim under
// the face (the arcs' ends are the rim's crossings with the face's edges, pairs (B)), or
// three points at 120 deg when the whole rim is under it.
std::vector<double> LevelFaceArcs(const Plate& plate, const PegFace& f) {
  const double Rp = plate.radius;
  std::vector<double> crossings;
  const Eigen::Vector2d centre = f.centre.head<2>();
  const Eigen::Vector2d e1 = f.axis1.head<2>() * f.half1, e2 = f.axis2.head<2>() * f.half2;
  const std::array<Eigen::Vector2d, 4> corners = {centre - e1 - e2, centre + e1 - e2,
                                                  centre + e1 + e2, centre - e1 + e2};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = corners[i], d = corners[(i + 1) % 4] - corners[i];
    // |a + t d|^2 = Rp^2.
    const double A = d.squaredNorm(), B = a.dot(d), C = a.squaredNorm() - Rp * Rp;
    const double disc = B * B - A * C;
    if (!(disc >= 0) || !(A > 0)) continue;
    for (const double t : {(-B - std::sqrt(disc)) / A, (-B + std::sqrt(disc)) / A}) {
      if (t >= 0 && t <= 1) crossings.push_back(std::atan2(a.y() + t * d.y(), a.x() + t * d.x()));
    }
  }
  const auto under_xy = [&](double beta) {
    const Eigen::Vector2d x = RimPoint(plate, beta).head<2>() - centre;
    return std::abs(x.dot(f.axis1.head<2>())) <= f.half1 &&
           std::abs(x.dot(f.axis2.head<2>())) <= f.half2;
  };
  std::vector<double> out;
  constexpr double kTwoPi = 2 * std::numbers::pi;
  if (crossings.empty()) {
    if (under_xy(0)) out = {0, kTwoPi / 3, 2 * kTwoPi / 3};
    return out;
  }
  std::sort(crossings.begin(), crossings.end());
  for (std::size_t i = 0; i < crossings.size(); ++i) {
    const double lo = crossings[i];
    const double hi = i + 1 < crossings.size() ? crossings[i + 1] : crossings[0] + kTwoPi;
    if (hi - lo <= 1e-12) continue;
    const double mid = 0.5 * (lo + hi);
    if (under_xy(mid)) out.push_back(mid);
  }
  return out;
}

// The rim against peg faces.
void AddRimFaceContacts(const PlateQuery& q) {
  const double Rp = q.plate.radius;
  for (const PegFace& f : PegFaces(q.peg)) {
    // The face must look down onto the plate: its inward normal -m is the contact normal.
    const Vector3d n = -f.m;
    if (n.z() < -kConeSlack) continue;
    const double spread = Rp * std::hypot(f.m.x(), f.m.y());
    std::vector<double> angles;
    if (spread <= kFlatTolerance) {
      angles = LevelFaceArcs(q.plate, f);
    } else {
      angles = {std::atan2(-f.m.y(), -f.m.x())};  // the rim point deepest along -m
    }
    for (const double beta : angles) {
      const Vector3d e = RimPoint(q.plate, beta);
      const double gap = f.m.dot(e - f.centre);
      if (!(gap < q.margin)) continue;
      const Vector3d witness = e - gap * f.m;
      if (!OnPegFace(f, witness)) continue;
      if (gap < 0) {
        // The rim point inside the peg: only where this face is its nearest way out.
        const auto depth = DepthInPeg(q.peg, e);
        if (!depth || -gap > *depth + kBoundaryTolerance) continue;
      }
      q.out->push_back(MakeContact(e, n, gap, f.name, "base.edge.top", true));
    }
  }
}

// Peg edges against the side: the edge point nearest the plate's axis, when it is beside the
// side (a vertical edge is flat along the side: its ends are the vertex and rim pairs).
void AddEdgeSideContacts(const PlateQuery& q) {
  const double Rp = q.plate.radius, D = q.plate.depth;
  for (const PegEdge& pe : q.peg.edges) {
    const Eigen::Vector2d gxy = pe.g.head<2>();
    const double g2 = gxy.squaredNorm();
    if (g2 <= kParallelSine) continue;
    const double s = -pe.p0.head<2>().dot(gxy) / g2;
    if (s < 0 || s > pe.length) continue;
    const Vector3d p = pe.p0 + s * pe.g;
    const double rho = p.head<2>().norm();
    if (p.z() > 0 || p.z() < -D || !(rho > 0)) continue;
    const double gap = rho - Rp;
    if (!(gap < q.margin) || gap < -kBoundaryTolerance) continue;
    const Vector3d radial(p.x() / rho, p.y() / rho, 0);
    if (!InPegEdgeCone(pe, -radial)) continue;
    q.out->push_back(MakeContact(Vector3d(Rp * radial.x(), Rp * radial.y(), p.z()), radial, gap,
                                 pe.name, "base.side", true));
  }
}

// Removes contacts found twice (same peg feature, point, normal and gap), keeping the first
// (face pairs come before edge pairs), then sorts.
void DeduplicateBoxContacts(std::vector<ContactPoint>& contacts) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const ContactPoint& c = contacts[i];
    const bool duplicate =
        std::any_of(contacts.begin(), contacts.begin() + kept, [&](const ContactPoint& u) {
          return u.peg_feature == c.peg_feature && (u.p_HC - c.p_HC).norm() <= kSameContact &&
                 (u.nhat_H - c.nhat_H).norm() <= kSameContact &&
                 std::abs(u.gap - c.gap) <= kSameContact;
        });
    if (duplicate) continue;
    if (kept != i) contacts[kept] = std::move(contacts[i]);
    ++kept;
  }
  contacts.resize(kept);
  SortContacts(contacts);
}

}  // namespace

std::vector<ContactPoint> FindSquareHoleContacts(const geometry::Peg& peg,
                                                 const geometry::Hole& hole,
                                                 const Eigen::Isometry3d& X_HP, double margin) {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  FM_DEMAND(std::isfinite(margin) && margin >= 0, "margin must be >= 0 and finite");
  CheckParts(peg, hole);
  const BoxPeg box = MakeBoxPeg(peg, X_HP);
  std::vector<ContactPoint> contacts;
  // The hole part lies in z <= 0: a peg whose lowest vertex is a margin above has no contact.
  const double lowest =
      std::min_element(box.vertices.begin(), box.vertices.end(), [](const auto& a, const auto& b) {
        return a.p.z() < b.p.z();
      })->p.z();
  if (lowest >= margin) return contacts;
  const SquareHole model = MakeSquareHole(hole);
  const Query query{model, box, margin, &contacts};
  AddVertexFaceContacts(query);
  AddVertexEdgeContacts(query);
  AddEdgeEdgeContacts(query);
  for (const ContactPoint& c : contacts) {
    FM_DEMAND(c.p_HC.allFinite() && c.nhat_H.allFinite() && std::isfinite(c.gap),
              "non-finite box contact");
  }
  DeduplicateBoxContacts(contacts);
  return contacts;
}

std::vector<ContactPoint> FindBoxPlateContacts(const geometry::Peg& peg,
                                               const geometry::Plate& plate,
                                               const Eigen::Isometry3d& X_HP, double margin) {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  FM_DEMAND(std::isfinite(margin) && margin >= 0, "margin must be >= 0 and finite");
  if (peg.shape != geometry::PegShape::kBox) {
    throw std::invalid_argument("FindBoxPlateContacts: needs a box peg, got a " +
                                std::string(geometry::ToString(peg.shape)) + " peg");
  }
  if (!(peg.radius > 0 && peg.length > 0 && std::isfinite(peg.radius) &&
        std::isfinite(peg.length))) {
    throw std::invalid_argument(
        "FindBoxPlateContacts: peg half-width and length must be > 0 and finite");
  }
  if (!(plate.radius > 0 && plate.depth > 0 && std::isfinite(plate.radius) &&
        std::isfinite(plate.depth))) {
    throw std::invalid_argument(
        "FindBoxPlateContacts: plate radius and thickness must be > 0 and finite");
  }
  const BoxPeg box = MakeBoxPeg(peg, X_HP);
  std::vector<ContactPoint> contacts;
  const double lowest =
      std::min_element(box.vertices.begin(), box.vertices.end(), [](const auto& a, const auto& b) {
        return a.p.z() < b.p.z();
      })->p.z();
  if (lowest >= margin) return contacts;
  const Plate model{plate.radius, plate.depth};
  const PlateQuery query{model, box, margin, &contacts};
  AddVertexPlateContacts(query);
  AddVertexRimContacts(query);
  AddEdgeRimContacts(query);
  AddRimFaceContacts(query);
  AddEdgeSideContacts(query);
  for (const ContactPoint& c : contacts) {
    FM_DEMAND(c.p_HC.allFinite() && c.nhat_H.allFinite() && std::isfinite(c.gap),
              "non-finite box contact");
  }
  DeduplicateBoxContacts(contacts);
  ConvexSolid solid;
  solid.shape = ConvexSolid::Shape::kBox;
  solid.radius = peg.radius;
  solid.length = peg.length;
  solid.X_HS = X_HP;
  AddPassThroughContact(solid, plate.radius, plate.depth, contacts);
  return contacts;
}

}  // namespace finemotion::contact
