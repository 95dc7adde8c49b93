// Planar contact between a rectangular peg and the hole part (a slot, with or without
// chamfer) or a base plate, all in the x-y plane of H.
//
// The obstacle is a polyline with its material on the right of the direction of travel
// (so its free-space normal is the left normal); the peg is a convex polygon. Contacts are
// vertex-against-edge pairs both ways — a peg corner against an obstacle edge (the normal
// is the obstacle's), an obstacle convex corner against a peg side (the normal is the
// peg's) — plus corner-against-corner pairs that no edge pair covers. Everything is
// computed relative to the mouth, in closed form: gaps are exact to rounding (~1e-18 m at
// centimetre scale).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "contact/analytic_contact.h"
#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

using Eigen::Vector2d;

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
Vector2d LeftNormal(const Vector2d& d) { return Vector2d(-d.y(), d.x()); }

struct Obstacle {
  std::vector<Vector2d> vertices;       // the polyline, material on the right
  std::vector<std::string> edge_names;  // edge k runs from vertex k to k + 1 (mod n if closed)
  std::vector<std::string> vertex_names;
  bool closed = false;

  std::size_t EdgeCount() const { return closed ? vertices.size() : vertices.size() - 1; }
  const Vector2d& EdgeStart(std::size_t k) const { return vertices[k]; }
  const Vector2d& EdgeEnd(std::size_t k) const { return vertices[(k + 1) % vertices.size()]; }
  // A convex corner of the material (a right turn of the polyline): only these can touch a
  // peg side in a point.
  bool IsConvexVertex(std::size_t k) const {
    if (!closed && (k == 0 || k + 1 == vertices.size())) return false;
    const std::size_t n = vertices.size();
    const Vector2d in = vertices[k] - vertices[(k + n - 1) % n];
    const Vector2d out = vertices[(k + 1) % n] - vertices[k];
    return Cross(in, out) < 0;
  }
};

// The slot's profile from far left to far right along the top surface, down the left wall,
// across the bottom and up the right wall. "Far" is far enough that no peg of this task can
// reach the polyline's open ends.
Obstacle MakeSlotObstacle(const geometry::Peg& peg, const geometry::Hole& hole) {
  const double R = hole.radius;
  const double w = hole.chamfer;
  const double h = w > 0 ? w * std::tan(hole.chamfer_angle) : 0.0;
  const double D = hole.depth;
  const double far = R + w + 4.0 * (peg.length + peg.radius + D);
  Obstacle o;
  o.vertices = {{-far, 0}, {-(R + w), 0}};
  o.vertex_names = {"hole.top.left_end", w > 0 ? "hole.edge.chamfer.left" : "hole.edge.mouth.left"};
  o.edge_names = {"hole.top.left"};
  if (w > 0) {
    o.vertices.push_back({-R, -h});
    o.vertex_names.push_back("hole.edge.mouth.left");
    o.edge_names.push_back("hole.chamfer.left");
  }
  o.vertices.insert(o.vertices.end(), {{-R, -D}, {R, -D}});
  o.vertex_names.insert(o.vertex_names.end(),
                        {"hole.corner.bottom_left", "hole.corner.bottom_right"});
  o.edge_names.insert(o.edge_names.end(), {"hole.wall.left", "hole.bottom"});
  if (w > 0) {
    o.vertices.push_back({R, -h});
    o.vertex_names.push_back("hole.edge.mouth.right");
    o.edge_names.push_back("hole.wall.right");
    o.vertices.push_back({R + w, 0});
    o.vertex_names.push_back("hole.edge.chamfer.right");
    o.edge_names.push_back("hole.chamfer.right");
  } else {
    o.vertices.push_back({R, 0});
    o.vertex_names.push_back("hole.edge.mouth.right");
    o.edge_names.push_back("hole.wall.right");
  }
  o.vertices.push_back({far, 0});
  o.vertex_names.push_back("hole.top.right_end");
  o.edge_names.push_back("hole.top.right");
  return o;
}

// The plate, clockwise so that its material is on the right: up its left side, across its
// top, down its right side, back along its bottom.
Obstacle MakePlateObstacle(const geometry::Plate& plate) {
  const double R = plate.radius;
  const double D = plate.depth;
  Obstacle o;
  o.closed = true;
  o.vertices = {{-R, -D}, {-R, 0}, {R, 0}, {R, -D}};
  o.vertex_names = {"base.corner.bottom_left", "base.edge.left", "base.edge.right",
                    "base.corner.bottom_right"};
  o.edge_names = {"base.side.left", "base.top", "base.side.right", "base.bottom"};
  return o;
}

struct PegPolygon {
  std::array<Vector2d, 4> corners;  // in H, counter-clockwise
  std::array<std::string, 4> corner_names;
  std::array<std::string, 4> side_names;  // side k runs from corner k to k + 1
};

PegPolygon PlacePeg(const geometry::Peg& peg, const Eigen::Isometry3d& X_HP) {
  const double r = peg.radius;
  const double L = peg.length;
  const std::array<Vector2d, 4> in_P = {Vector2d(-r, 0), Vector2d(r, 0), Vector2d(r, L),
                                        Vector2d(-r, L)};
  PegPolygon p;
  const Eigen::Matrix2d R_HP = X_HP.linear().topLeftCorner<2, 2>();
  const Vector2d p_HP = X_HP.translation().head<2>();
  for (int k = 0; k < 4; ++k) p.corners[k] = p_HP + R_HP * in_P[k];
  p.corner_names = {"peg.corner.bottom_left", "peg.corner.bottom_right", "peg.corner.top_right",
                    "peg.corner.top_left"};
  p.side_names = {"peg.face.bottom", "peg.side.right", "peg.face.top", "peg.side.left"};
  return p;
}

// Even-odd test of a point against the obstacle's material. An open polyline is closed far
// below (its ends lie on y = 0), which is where the block's material continues.
bool InsideMaterial(const Obstacle& o, const Vector2d& q) {
  std::vector<Vector2d> ring = o.vertices;
  if (!o.closed) {
    const double below = -1e3 * (std::abs(ring.front().x()) + 1.0);
    ring.push_back({ring.back().x(), below});
    ring.push_back({ring.front().x(), below});
  }
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vector2d& a = ring[i];
    const Vector2d& b = ring[j];
    if ((a.y() > q.y()) != (b.y() > q.y())) {
      const double x_cross = a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (q.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

struct Candidate {
  ContactPoint contact;
  bool penetrating = false;
};

ContactPoint MakeContact(const Vector2d& point, const Vector2d& normal, double gap,
                         std::string peg_feature, std::string hole_feature, bool normal_on_peg) {
  ContactPoint c;
  c.p_HC = Eigen::Vector3d(point.x(), point.y(), 0.0);
  c.nhat_H = Eigen::Vector3d(normal.x(), normal.y(), 0.0);
  c.gap = gap;
  c.peg_feature = std::move(peg_feature);
  c.hole_feature = std::move(hole_feature);
  c.normal_on_peg = normal_on_peg;
  return c;
}

// A vertex this close to a surface is on it: rounding of centimetre coordinates is ~1e-17 m,
// so 1e-14 m leaves room for parts up to metres.
constexpr double kOnSurface = 1e-14;

// Keeps, for one vertex, the edge pairs that are contacts: all with gap in
// [-kOnSurface, margin) when the vertex is outside the other body or on its surface; when it
// is strictly inside (every pair penetrates), only the pairs of least penetration — the
// others are the far side of that body.
void KeepContacts(std::vector<Candidate>& pairs, bool inside, std::vector<ContactPoint>& out) {
  const bool on_surface = std::any_of(
      pairs.begin(), pairs.end(), [](const Candidate& c) { return c.contact.gap >= -kOnSurface; });
  if (!inside || on_surface) {
    for (Candidate& c : pairs) {
      if (c.contact.gap >= -kOnSurface) out.push_back(std::move(c.contact));
    }
    return;
  }
  double least = std::numeric_limits<double>::infinity();
  for (const Candidate& c : pairs) {
    if (c.contact.gap < 0) least = std::min(least, -c.contact.gap);
  }
  for (Candidate& c : pairs) {
    if (c.contact.gap < 0 && -c.contact.gap <= least + 1e-12) out.push_back(std::move(c.contact));
  }
}

std::vector<ContactPoint> FindContactsAgainst(const geometry::Peg& peg, const Obstacle& o,
                                              const Eigen::Isometry3d& X_HP, double margin) {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  FM_DEMAND(std::isfinite(margin) && margin >= 0, "margin must be >= 0 and finite");
  const PegPolygon peg_polygon = PlacePeg(peg, X_HP);
  std::vector<ContactPoint> contacts;

  // 1. Peg corners against obstacle edges: the obstacle's normal.
  for (int k = 0; k < 4; ++k) {
    const Vector2d& c = peg_polygon.corners[k];
    const bool inside = InsideMaterial(o, c);
    std::vector<Candidate> pairs;
    for (std::size_t e = 0; e < o.EdgeCount(); ++e) {
      const Vector2d a = o.EdgeStart(e);
      const Vector2d d = o.EdgeEnd(e) - a;
      const double length2 = d.squaredNorm();
      const double t = (c - a).dot(d) / length2;
      if (t < 0 || t > 1) continue;
      const Vector2d n = LeftNormal(d).normalized();
      const double gap = n.dot(c - a);
      if (gap >= margin) continue;
      pairs.push_back(
          {MakeContact(a + t * d, n, gap, peg_polygon.corner_names[k], o.edge_names[e], false),
           gap < 0});
    }
    KeepContacts(pairs, inside, contacts);
  }

  // 2. Obstacle convex corners against peg sides: the peg's normal, reversed (the force on
  // the peg points into it).
  for (std::size_t v = 0; v < o.vertices.size(); ++v) {
    if (!o.IsConvexVertex(v)) continue;
    const Vector2d& q = o.vertices[v];
    std::vector<Candidate> pairs;
    bool inside = true;
    for (int s = 0; s < 4; ++s) {
      const Vector2d a = peg_polygon.corners[s];
      const Vector2d d = peg_polygon.corners[(s + 1) % 4] - a;
      const Vector2d outward = -LeftNormal(d).normalized();  // counter-clockwise polygon
      const double gap = outward.dot(q - a);
      if (gap >= 0) inside = false;
      const double t = (q - a).dot(d) / d.squaredNorm();
      if (t < 0 || t > 1 || gap >= margin) continue;
      pairs.push_back(
          {MakeContact(q, -outward, gap, peg_polygon.side_names[s], o.vertex_names[v], true),
           gap < 0});
    }
    KeepContacts(pairs, inside, contacts);
  }

  // 3. Corner against corner, where neither lies in the other's edge slabs: the normal runs
  // from the obstacle corner to the peg corner.
  for (std::size_t v = 0; v < o.vertices.size(); ++v) {
    if (!o.IsConvexVertex(v)) continue;
    for (int k = 0; k < 4; ++k) {
      const Vector2d delta = peg_polygon.corners[k] - o.vertices[v];
      const double distance = delta.norm();
      if (distance >= margin || distance == 0.0) continue;
      const bool covered =
          std::any_of(contacts.begin(), contacts.end(), [&](const ContactPoint& c) {
            return (c.peg_feature == peg_polygon.corner_names[k] ||
                    c.hole_feature == o.vertex_names[v]) &&
                   (c.p_HC.head<2>() - o.vertices[v]).norm() <= margin;
          });
      if (!covered) {
        contacts.push_back(MakeContact(o.vertices[v], delta / distance, distance,
                                       peg_polygon.corner_names[k], o.vertex_names[v], false));
      }
    }
  }
  SortContacts(contacts);
  return contacts;
}

}  // namespace

std::vector<ContactPoint> FindSlotContacts(const geometry::Peg& peg, const geometry::Hole& hole,
                                           const Eigen::Isometry3d& X_HP, double margin) {
  return FindContactsAgainst(peg, MakeSlotObstacle(peg, hole), X_HP, margin);
}

std::vector<ContactPoint> FindPlanarPlateContacts(const geometry::Peg& peg,
                                                  const geometry::Plate& plate,
                                                  const Eigen::Isometry3d& X_HP, double margin) {
  return FindContactsAgainst(peg, MakePlateObstacle(plate), X_HP, margin);
}

}  // namespace finemotion::contact
