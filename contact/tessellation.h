#pragma once
// Triangle meshes of the parametric parts (geometry/parts.h), for the mesh-based contact
// model (contact/fcl_contact.h) and for export (contact/stl_mesh.h).
//
// Frames and extents (docs/notation.md):
// - Pegs are meshed in the peg frame P: origin at the centre of the bottom face, +z along the
//   axis away from the tip, the part occupying 0 <= z <= length.
// - Hole parts are meshed in the hole frame H: mouth plane z = 0, +z out of the hole. The
//   part is a square block occupying |x|, |y| <= HoleBlockExtents::half_width and
//   -(depth + floor) <= z <= 0, minus the bore (and its chamfer). The analytic model treats
//   the top surface as unbounded; the block is large enough (see HoleBlockExtentsOf) that a
//   peg near the mouth never reaches its outer edge.
//
// Circles are replaced by regular polygons with their vertices ON the true circle
// (inscribed) and a vertex at angle 0 (on +x). An inscribed polygon lies inside its circle,
// by at most TessellationTolerance(radius, segments) at the middle of each edge. Hence:
// - the meshed peg is slightly thinner than the true peg: mesh gaps to it are larger, by at
//   most TessellationTolerance(peg radius);
// - the meshed bore is slightly narrower than the true bore (its walls and mouth edge stand
//   inward): mesh gaps to it are smaller, by at most TessellationTolerance(bore radius).
// So a mesh gap lies within [true gap - tol(R), true gap + tol(r)]; points on the meshes lie
// on the true surfaces to within the same tolerances.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "geometry/parts.h"

namespace finemotion::contact {

// Polygon sides for a circle unless the caller asks otherwise: on a 10 mm radius the
// polygon departs from the circle by 0.75 um (TessellationTolerance), well below the 20 um
// clearances of the example tasks.
inline constexpr int kDefaultSegments = 256;

// A closed triangle surface in the frame of its part.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;       // m, in the part's frame
  std::vector<std::array<int, 3>> triangles;   // indices into vertices, counter-clockwise
                                               // seen from outside (normals point out)
  std::vector<std::string> triangle_features;  // empty, or one name per triangle naming the
                                               // parametric face it belongs to ("peg.side",
                                               // "hole.wall", ...); meshes read from files
                                               // have none
};

// r (1 - cos(pi / segments)): the largest distance between a circle of radius `radius` and
// its inscribed regular `segments`-gon (at the middle of each edge). m. Demands radius >= 0
// and segments >= 3.
double TessellationTolerance(double radius, int segments);

// The outer size of a meshed hole block, chosen so that the block extends well past any peg
// that fits the hole: a rim of max(4 R, 10 mm) around the mouth (R the bore radius or
// half-width, the mouth being R + chamfer), and a floor max(R, 5 mm) thick under the bottom.
struct HoleBlockExtents {
  double half_width = 0;  // m: the block occupies |x|, |y| <= half_width
  double floor = 0;       // m: thickness under the hole bottom; the underside is at
                          // z = -(depth + floor)
};
HoleBlockExtents HoleBlockExtentsOf(const geometry::Hole& hole);

// A cylinder peg (radius r, length L) as a prism over the inscribed `segments`-gon: bottom
// disc (feature "peg.face.bottom"), top disc ("peg.face.top"), side quads ("peg.side").
// Discs (here and the hole bottom) are not fans but nested rings of half the radius and
// half the vertices, ending in a small fan: two fans pressed together would pair each of
// their triangles with every other at the centre, which makes a face contact query cost
// segments^2 triangle pairs.
// Throws std::invalid_argument unless peg.shape is kCylinder, radius and length are positive
// and finite, and segments >= 3.
TriangleMesh TessellateCylinderPeg(const geometry::Peg& peg, int segments = kDefaultSegments);

// A box peg of square section (half-width r) and length L: 12 triangles ("peg.face.bottom",
// "peg.face.top", "peg.side"). Throws std::invalid_argument unless peg.shape is kBox with
// positive finite sizes.
TriangleMesh TessellateBoxPeg(const geometry::Peg& peg);

// The block with a round hole: top surface ("hole.top") from the mouth polygon to the outer
// square, the chamfer frustum from radius R + chamfer at z = 0 down to R at
// z = -chamfer * tan(chamfer_angle) ("hole.chamfer", only if chamfer > 0), the bore wall
// down to z = -depth ("hole.wall"), the hole bottom ("hole.bottom"), and the block's sides
// and underside ("hole.outer"). Throws std::invalid_argument unless hole.shape is kRound,
// radius and depth are positive and finite, the chamfer (if any) has an angle in (0, pi/2)
// and ends above the bottom, and segments >= 3.
TriangleMesh TessellateRoundHoleBlock(const geometry::Hole& hole, int segments = kDefaultSegments);

// The same for a square hole of half-width R (the chamfer a pyramid frustum from half-width
// R + chamfer at z = 0 to R). Exact: no tessellation error. Throws as above for kSquare.
TriangleMesh TessellateSquareHoleBlock(const geometry::Hole& hole);

// Signed volume enclosed by the mesh (divergence theorem over its triangles), m^3: positive
// for a closed mesh with outward normals.
double SignedVolume(const TriangleMesh& mesh);

// Empty if the mesh is a closed, consistently oriented surface: indices in range, no
// triangle with repeated vertices or zero area, every edge used by exactly two triangles in
// opposite directions, feature names absent or one per triangle, and a positive signed
// volume (outward normals). Otherwise the first defect found, in words.
std::string DescribeMeshDefect(const TriangleMesh& mesh);

}  // namespace finemotion::contact
