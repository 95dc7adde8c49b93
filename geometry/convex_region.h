#pragma once
// Exact convex regions from linear inequalities (the rotation zones of PHYSICS.md §6-7).
// The inequalities come in doubles; their intersection is computed exactly (CGAL's exact
// kernel), and only the final vertices are rounded to doubles. CGAL stays inside
// convex_region.cc: it costs 20-40 s to compile a file that includes it.

#include <Eigen/Core>
#include <vector>

namespace finemotion::geometry {

// The open half-plane {p : normal . p < offset}.
struct HalfPlane {
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double offset = 0;
};

// An axis-aligned box [min, max] the regions are clipped to.
struct Box2 {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Ones();
};

struct ConvexPolygon {
  // Counter-clockwise, without repeated or collinear vertices; empty when `empty`.
  std::vector<Eigen::Vector2d> vertices;
  bool empty = true;    // the intersection within the box has no interior
  bool bounded = true;  // the intersection of the half-planes alone (before clipping) is
                        // bounded; meaningful when not empty
  double area = 0;      // m^2, exact area rounded once
};

// The intersection of the half-planes, clipped to the box. Demands finite inputs, non-zero
// normals and a box with min < max.
ConvexPolygon IntersectHalfPlanes(const std::vector<HalfPlane>& half_planes, const Box2& box);

// Whether the point lies strictly inside every half-plane (exact, on the doubles given).
bool SatisfiesAll(const std::vector<HalfPlane>& half_planes, const Eigen::Vector2d& point);

// The open half-space {p : normal . p < offset}.
struct HalfSpace {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double offset = 0;
};

struct Box3 {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
};

struct ConvexPolyhedron {
  std::vector<Eigen::Vector3d> vertices;  // without repeats
  std::vector<std::vector<int>> faces;    // vertex indices, counter-clockwise seen from
                                          // outside
  bool empty = true;                      // no interior inside the box
  bool bounded = true;                    // the intersection of the half-spaces alone is bounded
  double volume = 0;                      // m^3, exact volume rounded once
};

// The intersection of the half-spaces, clipped to the box, computed exactly. A half-space
// whose normal is zero is all of space when 0 < offset and empty otherwise. Demands finite
// inputs and a box with min < max.
ConvexPolyhedron IntersectHalfSpaces(const std::vector<HalfSpace>& half_spaces, const Box3& box);

bool SatisfiesAll(const std::vector<HalfSpace>& half_spaces, const Eigen::Vector3d& point);

}  // namespace finemotion::geometry
