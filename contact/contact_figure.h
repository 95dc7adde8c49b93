#pragma once
// The SVG figure of `finemotion contact --svg` (docs/contact.md, the paper's Fig. 1 and
// Fig. 4): hole part, peg, contact points, friction cones and both rotation zones.
//
// Planar tasks are drawn in their own x-y plane (contact_figure.cc). 3D tasks are drawn as a
// section through the hole axis (contact_figure_spatial.cc), in the plane whose normal is the
// horizontal part of the zones' moment axis a: for the default a = z x peg axis it is the
// peg's plane of tilt, and the figure reads like the planar one. The section's helpers are
// declared here so that tests can check them against closed forms.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "contact/contact_report.h"
#include "geometry/convex_region.h"
#include "geometry/parts.h"
#include "io/svg_writer.h"
#include "io/task.h"

namespace finemotion::contact {

// The figure for the report's dimension: PlanarContactSvg or SpatialContactSvg.
std::string ContactReportSvg(const ContactReport& report, const io::Task& task);

// Planar only (demands dimension 2): hole part, peg, contacts, cones, zones, and for a single
// reaction the partitioning line.
std::string PlanarContactSvg(const ContactReport& report, const io::Task& task);

// 3D only (demands dimension 3): the section described above, with the hole part's section,
// the peg's outline projected onto the section plane, every contact projected onto it
// (labelled with its distance from the plane when that exceeds 1 µm), each contact's
// polyhedral friction cone projected onto it (its two outermost edges), and the sections of
// Z+_a (ccw) and Z-_a (cw).
std::string SpatialContactSvg(const ContactReport& report, const io::Task& task);

// A plane through the origin of H with an orthonormal right-handed frame (e_s, e_z, normal):
// e_s x e_z = normal. In-plane coordinates of a point p are (s, z) = (e_s . p, e_z . p).
struct SectionPlane {
  Eigen::Vector3d e_s = Eigen::Vector3d::UnitX();      // unit, horizontal
  Eigen::Vector3d e_z = Eigen::Vector3d::UnitZ();      // unit, the hole axis
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitY();  // unit, e_s x e_z: towards the viewer
};

// The section plane for moment axis `axis` (in H, any length > 0): the plane through the hole
// axis z whose normal is the normalised horizontal part a_h of the axis, with
// e_s = z x a_h and e_z = z, so the figure is seen from +a_h and a positive (ccw) moment about
// a horizontal axis a turns counter-clockwise on the page. For an axis within 1e-9 rad of
// vertical, whose horizontal part has no direction, the x-z plane with e_s = x (normal -y).
// Demands a finite, non-zero axis.
SectionPlane MakeSectionPlane(const Eigen::Vector3d& axis);

// (s, z) of a point of H in the plane, and its signed distance from the plane (m, along the
// normal).
Eigen::Vector2d ToSection(const SectionPlane& plane, const Eigen::Vector3d& p_H);
double SectionOffset(const SectionPlane& plane, const Eigen::Vector3d& p_H);

// A planar cut of a convex polyhedron, in the plane's (s, z) coordinates.
struct SectionPolygon {
  std::vector<Eigen::Vector2d> vertices;  // counter-clockwise in (s, z), no repeats; empty when
                                          // `empty`
  bool empty = true;  // the cut has no area: the plane misses the polyhedron or only touches
                      // it along an edge or at a vertex
  double area = 0;    // m^2
};

// The cut of a closed convex polyhedron (as ConvexPolyhedron: vertices and faces) by the
// plane: the convex hull of the vertices lying on the plane and of the points where edges
// cross it. A face lying in the plane is its own cut. Vertices within 1e-12 of the
// polyhedron's size from the plane count as on it, so a cut through a face or a vertex is not
// lost to rounding. An empty polyhedron gives an empty cut.
SectionPolygon SlicePolyhedron(const geometry::ConvexPolyhedron& polyhedron,
                               const SectionPlane& plane);

// The convex hull of points in a plane, counter-clockwise, without repeated or collinear
// points (fewer than three points back when they span no area).
std::vector<Eigen::Vector2d> ConvexHull2(std::vector<Eigen::Vector2d> points);

// The projection along the plane's normal of a polyhedral friction cone with the given edge
// directions (in H), as its two bounding unit directions in (s, z), {first, second} with the
// projected cone turning counter-clockwise from first to second (the same when every edge
// projects to one direction). Empty when the projection is a half-plane or more (the cone
// holds a direction along the normal, or nearly), or when every edge is along the normal.
std::vector<Eigen::Vector2d> ProjectedConeEdges(const std::vector<Eigen::Vector3d>& edges,
                                                const SectionPlane& plane);

// The peg's outline projected orthogonally onto the plane, in (s, z): the projection of the
// solid peg (cylinder or box) at pose X_HP, which is convex. A box is exact (the hull of its
// eight projected corners); a cylinder is the hull of its two rims sampled at 256 points each,
// which includes the rims' extremes across the plane's normal, so a cylinder whose axis is
// parallel to the plane gives its exact rectangle, and otherwise lies within
// radius (1 - cos(pi / 256)) (0.8 µm on a 10 mm radius) inside the true outline.
std::vector<Eigen::Vector2d> PegSilhouette(const geometry::Peg& peg, const Eigen::Isometry3d& X_HP,
                                           const SectionPlane& plane);

// Shared by the planar and the 3D figure, so that both read alike.
namespace figure_detail {

io::SvgStyle Style(const char* stroke, double width, const char* fill = "none",
                   double fill_opacity = 1.0, const char* dash = "");

// The hole part's profile in a plane through its axis, as closed polygons of material in
// (lateral, axial) coordinates, m: a slot or bore of half-width R with its chamfer, reaching
// 4 * half past the axis sideways and below the bottom (off any view of half-width `half`), or
// the plate's rectangle. Lateral sizes (R, chamfer width, plate radius) are multiplied by
// `lateral_scale`: 1 for a slot, a round hole or a plate; 1 / max(|cos psi|, |sin psi|) for a
// square hole cut at the angle psi from its sides.
std::vector<std::vector<Eigen::Vector2d>> HolePartProfile(const io::Task& task, double half,
                                                          double lateral_scale = 1.0);

}  // namespace figure_detail

}  // namespace finemotion::contact
