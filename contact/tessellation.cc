#include "contact/tessellation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

using Eigen::Vector3d;

// Corner angles of the outer square closer than this to a polygon vertex's angle are taken
// to be that vertex: 2 pi / segments is far larger for any sensible segment count, and a
// near-duplicate vertex would make a zero-area triangle.
constexpr double kSameAngle = 1e-9;  // rad

std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("tessellation: " + message);
}

void RequirePositive(double value, const std::string& what) {
  Require(std::isfinite(value) && value > 0,
          what + " must be positive and finite, got " + Num(value) + " m");
}

void RequireSegments(int segments) {
  Require(segments >= 3, "segments must be at least 3, got " + std::to_string(segments));
}

// Appends to `mesh` while keeping triangle_features in step with triangles.
class MeshBuilder {
 public:
  int AddVertex(const Vector3d& p) {
    mesh_.vertices.push_back(p);
    return static_cast<int>(mesh_.vertices.size()) - 1;
  }
  // a, b, c counter-clockwise seen from outside (clockwise while a Flip is active).
  void AddTriangle(int a, int b, int c, const std::string& feature) {
    if (flipped_) std::swap(b, c);
    mesh_.triangles.push_back({a, b, c});
    mesh_.triangle_features.push_back(feature);
  }
  // While alive, triangles are added with the opposite orientation: for reusing a
  // +z-facing construction on a face that looks down.
  class Flip {
   public:
    Flip(MeshBuilder& builder, bool active) : builder_(builder), previous_(builder.flipped_) {
      builder_.flipped_ = previous_ != active;
    }
    ~Flip() { builder_.flipped_ = previous_; }
    Flip(const Flip&) = delete;
    Flip& operator=(const Flip&) = delete;

   private:
    MeshBuilder& builder_;
    bool previous_;
  };
  // A planar (or nearly planar) quad a, b, c, d counter-clockwise seen from outside.
  void AddQuad(int a, int b, int c, int d, const std::string& feature) {
    AddTriangle(a, b, c, feature);
    AddTriangle(a, c, d, feature);
  }
  // Ring of `n` vertices at height z, vertex k at angle 2 pi k / n.
  std::vector<int> AddRing(double radius, double z, int n) {
    std::vector<int> ring(n);
    for (int k = 0; k < n; ++k) {
      const double angle = 2 * std::numbers::pi * k / n;
      ring[k] = AddVertex(Vector3d(radius * std::cos(angle), radius * std::sin(angle), z));
    }
    return ring;
  }
  // Quads between two rings of equal size; `upper` and `lower` as seen by the caller, the
  // surface facing outward from the ring axis when outward_from_axis, else toward it.
  void AddBand(const std::vector<int>& upper, const std::vector<int>& lower, bool outward_from_axis,
               const std::string& feature) {
    const int n = static_cast<int>(upper.size());
    for (int k = 0; k < n; ++k) {
      const int k1 = (k + 1) % n;
      if (outward_from_axis) {
        AddQuad(lower[k], lower[k1], upper[k1], upper[k], feature);
      } else {
        AddQuad(lower[k], upper[k], upper[k1], lower[k1], feature);
      }
    }
  }
  // Fan from `centre` over `ring`, facing +z if up, else -z.
  void AddFan(int centre, const std::vector<int>& ring, bool up, const std::string& feature) {
    const int n = static_cast<int>(ring.size());
    for (int k = 0; k < n; ++k) {
      const int k1 = (k + 1) % n;
      if (up) {
        AddTriangle(centre, ring[k], ring[k1], feature);
      } else {
        AddTriangle(centre, ring[k1], ring[k], feature);
      }
    }
  }
  const Vector3d& Vertex(int i) const { return mesh_.vertices[i]; }
  TriangleMesh Take() { return std::move(mesh_); }

 private:
  TriangleMesh mesh_;
  bool flipped_ = false;
};

// One vertex of a closed planar loop around the z axis, with its polar angle in [0, 2 pi).
struct LoopVertex {
  int index = 0;
  double angle = 0;
};

// Triangulates the planar annulus between two loops around the z axis, both star-shaped
// from the axis and listed by increasing angle from 0: each triangle spans consecutive
// angles, so none overlaps. Faces +z.
void StitchAnnulus(MeshBuilder& builder, const std::vector<LoopVertex>& inner,
                   const std::vector<LoopVertex>& outer, const std::string& feature) {
  const std::size_t n = inner.size();
  const std::size_t m = outer.size();
  auto next_angle = [](const std::vector<LoopVertex>& loop, std::size_t i) {
    return i + 1 < loop.size() ? loop[i + 1].angle : 2 * std::numbers::pi;
  };
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < n || j < m) {
    const bool advance_outer = i == n || (j < m && next_angle(outer, j) <= next_angle(inner, i));
    if (advance_outer) {
      builder.AddTriangle(inner[i % n].index, outer[j].index, outer[(j + 1) % m].index, feature);
      ++j;
    } else {
      builder.AddTriangle(inner[i].index, outer[j % m].index, inner[(i + 1) % n].index, feature);
      ++i;
    }
  }
}

// A planar disc at height z bounded by `ring` (n vertices, vertex k at angle 2 pi k / n, of
// radius `radius`), facing +z if up. Not a fan: the triangles of two fans pressed face to
// face all overlap at the centre (n^2 triangle pairs for a contact query); instead rings of
// half the radius and half the vertices each, stitched, down to a small fan, so that each
// triangle overlaps only a few of another such disc (about 3 n triangles in all).
void AddDisc(MeshBuilder& builder, const std::vector<int>& ring, double radius, double z, bool up,
             const std::string& feature) {
  // Below this many vertices a ring is closed by a fan.
  constexpr std::size_t kFanBelow = 16;
  auto loop_of = [](const std::vector<int>& indices) {
    std::vector<LoopVertex> loop;
    const std::size_t n = indices.size();
    for (std::size_t k = 0; k < n; ++k) {
      loop.push_back(
          {indices[k], 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n)});
    }
    return loop;
  };
  std::vector<int> outer = ring;
  double rho = radius;
  while (outer.size() >= kFanBelow) {
    rho /= 2;
    const std::vector<int> inner = builder.AddRing(rho, z, static_cast<int>(outer.size() / 2));
    MeshBuilder::Flip flip(builder, !up);
    StitchAnnulus(builder, loop_of(inner), loop_of(outer), feature);
    outer = inner;
  }
  builder.AddFan(builder.AddVertex(Vector3d(0, 0, z)), outer, up, feature);
}

// The block around a hole: outer square of half-width w at z = 0 (the loop `outer_top`,
// corners included, by increasing angle from 0), its sides down to z = -bottom and the
// underside. The four corners must be in outer_top.
void AddBlockSides(MeshBuilder& builder, const std::vector<LoopVertex>& outer_top, double w,
                   double bottom) {
  const std::string feature = "hole.outer";
  // Corners at 45, 135, 225, 315 degrees, underneath.
  std::array<int, 4> under{};
  for (int c = 0; c < 4; ++c) {
    const double angle = std::numbers::pi / 4 + c * std::numbers::pi / 2;
    under[c] = builder.AddVertex(
        Vector3d(std::copysign(w, std::cos(angle)), std::copysign(w, std::sin(angle)), -bottom));
  }
  // Side c runs from corner c-1 to corner c (counter-clockwise); collect its top vertices.
  const std::size_t m = outer_top.size();
  std::size_t start = 0;  // first corner in outer_top
  while (std::abs(outer_top[start].angle - std::numbers::pi / 4) > kSameAngle) ++start;
  for (int c = 0; c < 4; ++c) {
    std::vector<int> chain;  // top vertices from corner c to corner c + 1
    std::size_t k = start;
    chain.push_back(outer_top[k].index);
    do {
      k = (k + 1) % m;
      chain.push_back(outer_top[k].index);
    } while (std::abs(std::remainder(
                 outer_top[k].angle - (std::numbers::pi / 4 + (c + 1) * std::numbers::pi / 2),
                 2 * std::numbers::pi)) > kSameAngle);
    start = k;
    // Fan from the lower corner under the chain's start: the side is a convex polygon.
    const int b0 = under[c];
    const int b1 = under[(c + 1) % 4];
    for (std::size_t t = 0; t + 1 < chain.size(); ++t) {
      builder.AddTriangle(b0, chain[t + 1], chain[t], feature);
    }
    builder.AddTriangle(b0, b1, chain.back(), feature);
  }
  builder.AddQuad(under[0], under[3], under[2], under[1], feature);
}

// The outer square's top loop: the points of the square at the angles of a polygon's
// vertices (so the annulus triangles span one polygon edge each), plus its corners.
std::vector<LoopVertex> AddOuterSquareLoop(MeshBuilder& builder, double w,
                                           const std::vector<double>& angles) {
  std::vector<LoopVertex> loop;
  auto add = [&](double angle) {
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    const double scale = w / std::max(std::abs(c), std::abs(s));
    loop.push_back({builder.AddVertex(Vector3d(c * scale, s * scale, 0)), angle});
  };
  auto add_corner = [&](double angle) {
    loop.push_back({builder.AddVertex(Vector3d(std::copysign(w, std::cos(angle)),
                                               std::copysign(w, std::sin(angle)), 0)),
                    angle});
  };
  int corner = 0;
  for (double angle : angles) {
    while (corner < 4) {
      const double corner_angle = std::numbers::pi / 4 + corner * std::numbers::pi / 2;
      if (corner_angle < angle - kSameAngle) {
        add_corner(corner_angle);
        ++corner;
      } else {
        break;
      }
    }
    const double corner_angle = std::numbers::pi / 4 + corner * std::numbers::pi / 2;
    if (corner < 4 && std::abs(corner_angle - angle) <= kSameAngle) {
      add_corner(corner_angle);  // exact corner coordinates, not a rounded projection
      ++corner;
    } else {
      add(angle);
    }
  }
  for (; corner < 4; ++corner) add_corner(std::numbers::pi / 4 + corner * std::numbers::pi / 2);
  return loop;
}

void RequireHole(const geometry::Hole& hole, geometry::HoleShape shape) {
  Require(hole.shape == shape, std::string("expected a ") + std::string(geometry::ToString(shape)) +
                                   " hole, got " + std::string(geometry::ToString(hole.shape)));
  RequirePositive(hole.radius, "hole.radius");
  RequirePositive(hole.depth, "hole.depth");
  Require(std::isfinite(hole.chamfer) && hole.chamfer >= 0,
          "hole.chamfer must be >= 0 and finite, got " + Num(hole.chamfer) + " m");
  if (hole.chamfer > 0) {
    Require(hole.chamfer_angle > 0 && hole.chamfer_angle < std::numbers::pi / 2,
            "hole.chamfer_angle must lie in (0, pi/2) rad, got " + Num(hole.chamfer_angle));
    Require(hole.chamfer * std::tan(hole.chamfer_angle) < hole.depth,
            "the chamfer (" + Num(hole.chamfer * std::tan(hole.chamfer_angle)) +
                " m deep) must end above the hole bottom (" + Num(hole.depth) + " m)");
  }
}

}  // namespace

double TessellationTolerance(double radius, int segments) {
  FM_DEMAND(radius >= 0 && segments >= 3, "radius >= 0 and segments >= 3");
  // 1 - cos(x) = 2 sin^2(x / 2) without the cancellation of the direct form.
  const double half = std::sin(std::numbers::pi / (2.0 * segments));
  return 2 * radius * half * half;
}

HoleBlockExtents HoleBlockExtentsOf(const geometry::Hole& hole) {
  const double rim = std::max(4 * hole.radius, 10e-3);
  return HoleBlockExtents{hole.radius + hole.chamfer + rim, std::max(hole.radius, 5e-3)};
}

TriangleMesh TessellateCylinderPeg(const geometry::Peg& peg, int segments) {
  Require(peg.shape == geometry::PegShape::kCylinder,
          "expected a cylinder peg, got " + std::string(geometry::ToString(peg.shape)));
  RequirePositive(peg.radius, "peg.radius");
  RequirePositive(peg.length, "peg.length");
  RequireSegments(segments);
  MeshBuilder builder;
  const std::vector<int> bottom = builder.AddRing(peg.radius, 0, segments);
  const std::vector<int> top = builder.AddRing(peg.radius, peg.length, segments);
  AddDisc(builder, bottom, peg.radius, 0, /*up=*/false, "peg.face.bottom");
  AddDisc(builder, top, peg.radius, peg.length, /*up=*/true, "peg.face.top");
  builder.AddBand(top, bottom, /*outward_from_axis=*/true, "peg.side");
  return builder.Take();
}

TriangleMesh TessellateBoxPeg(const geometry::Peg& peg) {
  Require(peg.shape == geometry::PegShape::kBox,
          "expected a box peg, got " + std::string(geometry::ToString(peg.shape)));
  RequirePositive(peg.radius, "peg.radius");
  RequirePositive(peg.length, "peg.length");
  MeshBuilder builder;
  const double r = peg.radius;
  // Square corners counter-clockwise seen from +z, starting at (+r, -r).
  std::array<int, 4> bottom{};
  std::array<int, 4> top{};
  const std::array<std::array<double, 2>, 4> xy{{{r, -r}, {r, r}, {-r, r}, {-r, -r}}};
  for (int k = 0; k < 4; ++k) {
    bottom[k] = builder.AddVertex(Vector3d(xy[k][0], xy[k][1], 0));
    top[k] = builder.AddVertex(Vector3d(xy[k][0], xy[k][1], peg.length));
  }
  builder.AddQuad(bottom[0], bottom[3], bottom[2], bottom[1], "peg.face.bottom");
  builder.AddQuad(top[0], top[1], top[2], top[3], "peg.face.top");
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    builder.AddQuad(bottom[k], bottom[k1], top[k1], top[k], "peg.side");
  }
  return builder.Take();
}

TriangleMesh TessellateRoundHoleBlock(const geometry::Hole& hole, int segments) {
  RequireHole(hole, geometry::HoleShape::kRound);
  RequireSegments(segments);
  const HoleBlockExtents block = HoleBlockExtentsOf(hole);
  MeshBuilder builder;
  const double mouth_radius = hole.radius + hole.chamfer;
  const std::vector<int> mouth = builder.AddRing(mouth_radius, 0, segments);
  std::vector<int> wall_top = mouth;
  if (hole.chamfer > 0) {
    wall_top = builder.AddRing(hole.radius, -hole.chamfer * std::tan(hole.chamfer_angle), segments);
    builder.AddBand(mouth, wall_top, /*outward_from_axis=*/false, "hole.chamfer");
  }
  const std::vector<int> wall_bottom = builder.AddRing(hole.radius, -hole.depth, segments);
  builder.AddBand(wall_top, wall_bottom, /*outward_from_axis=*/false, "hole.wall");
  AddDisc(builder, wall_bottom, hole.radius, -hole.depth, /*up=*/true, "hole.bottom");

  std::vector<LoopVertex> inner;
  std::vector<double> angles;
  for (int k = 0; k < segments; ++k) {
    const double angle = 2 * std::numbers::pi * k / segments;
    inner.push_back({mouth[k], angle});
    angles.push_back(angle);
  }
  const std::vector<LoopVertex> outer = AddOuterSquareLoop(builder, block.half_width, angles);
  StitchAnnulus(builder, inner, outer, "hole.top");
  AddBlockSides(builder, outer, block.half_width, hole.depth + block.floor);
  return builder.Take();
}

TriangleMesh TessellateSquareHoleBlock(const geometry::Hole& hole) {
  RequireHole(hole, geometry::HoleShape::kSquare);
  const HoleBlockExtents block = HoleBlockExtentsOf(hole);
  MeshBuilder builder;
  // Squares as "rings" of 4 corners at 45 + 90 k degrees: a square of half-width h is the
  // 4-gon of circumradius h sqrt(2) turned by 45 degrees.
  auto add_square = [&](double half_width, double z) {
    std::vector<int> ring(4);
    for (int k = 0; k < 4; ++k) {
      const double angle = std::numbers::pi / 4 + k * std::numbers::pi / 2;
      ring[k] = builder.AddVertex(Vector3d(std::copysign(half_width, std::cos(angle)),
                                           std::copysign(half_width, std::sin(angle)), z));
    }
    return ring;
  };
  const std::vector<int> mouth = add_square(hole.radius + hole.chamfer, 0);
  std::vector<int> wall_top = mouth;
  if (hole.chamfer > 0) {
    wall_top = add_square(hole.radius, -hole.chamfer * std::tan(hole.chamfer_angle));
    builder.AddBand(mouth, wall_top, /*outward_from_axis=*/false, "hole.chamfer");
  }
  const std::vector<int> wall_bottom = add_square(hole.radius, -hole.depth);
  builder.AddBand(wall_top, wall_bottom, /*outward_from_axis=*/false, "hole.wall");
  builder.AddQuad(wall_bottom[0], wall_bottom[1], wall_bottom[2], wall_bottom[3], "hole.bottom");

  std::vector<LoopVertex> inner;
  for (int k = 0; k < 4; ++k) {
    inner.push_back({mouth[k], std::numbers::pi / 4 + k * std::numbers::pi / 2});
  }
  const std::vector<int> outer_ring = add_square(block.half_width, 0);
  std::vector<LoopVertex> outer;
  for (int k = 0; k < 4; ++k) {
    outer.push_back({outer_ring[k], std::numbers::pi / 4 + k * std::numbers::pi / 2});
  }
  // The trapezoids between the two squares; StitchAnnulus expects loops starting at angle 0,
  // so stitch them directly.
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    builder.AddQuad(inner[k].index, outer[k].index, outer[k1].index, inner[k1].index, "hole.top");
  }
  AddBlockSides(builder, outer, block.half_width, hole.depth + block.floor);
  return builder.Take();
}

double SignedVolume(const TriangleMesh& mesh) {
  // Sum of signed tetrahedra from the origin; the origin is inside or near every part, so
  // the terms stay of the size of the part.
  double six_volume = 0;
  for (const auto& t : mesh.triangles) {
    const Vector3d& a = mesh.vertices[t[0]];
    const Vector3d& b = mesh.vertices[t[1]];
    const Vector3d& c = mesh.vertices[t[2]];
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6;
}

std::string DescribeMeshDefect(const TriangleMesh& mesh) {
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  if (mesh.triangles.size() < 4) {
    return "a closed surface needs at least 4 triangles, the mesh has " +
           std::to_string(mesh.triangles.size());
  }
  if (!mesh.triangle_features.empty() && mesh.triangle_features.size() != mesh.triangles.size()) {
    return "triangle_features has " + std::to_string(mesh.triangle_features.size()) +
           " names for " + std::to_string(mesh.triangles.size()) + " triangles";
  }
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite()) return "vertex " + std::to_string(v) + " is not finite";
  }
  // Directed edge -> how many triangles use it in that direction.
  std::map<std::pair<int, int>, int> directed;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const std::string name = "triangle " + std::to_string(t);
    for (int i : tri) {
      if (i < 0 || i >= num_vertices) {
        return name + " refers to vertex " + std::to_string(i) + " of " +
               std::to_string(num_vertices);
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      return name + " repeats a vertex";
    }
    const Vector3d& a = mesh.vertices[tri[0]];
    const Vector3d& b = mesh.vertices[tri[1]];
    const Vector3d& c = mesh.vertices[tri[2]];
    const double longest =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    // Relative to its longest edge, so that it is independent of units: a triangle this flat
    // has no reliable normal.
    constexpr double kFlatTriangle = 1e-12;
    if ((b - a).cross(c - a).norm() <= kFlatTriangle * longest) {
      return name + " has (almost) zero area";
    }
    for (int k = 0; k < 3; ++k) ++directed[{tri[k], tri[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    const std::string name =
        "edge " + std::to_string(edge.first) + "-" + std::to_string(edge.second);
    if (count > 1)
      return name + " is used " + std::to_string(count) +
             " times in one direction "
             "(inconsistent orientation or a non-manifold edge)";
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end()) {
      return name + " has no opposite half-edge (the surface has a hole or a flipped triangle)";
    }
  }
  if (!(SignedVolume(mesh) > 0)) {
    return "signed volume " + Num(SignedVolume(mesh)) + " m^3 is not positive (normals point in)";
  }
  return "";
}

}  // namespace finemotion::contact
