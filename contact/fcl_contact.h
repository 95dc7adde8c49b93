#pragma once
// Contact between two triangle meshes — a peg and a hole part, tessellated parametric parts
// or meshes read from STL — found through FCL's bounding-volume hierarchies (FCL stays in
// fcl_contact.cc).
//
// How a query works:
// 1. Broadphase: a dual traversal of the two OBBRSS trees (fcl::BVHModel<fcl::OBBRSSd>),
//    inner nodes tested with their OBBs grown by the margin, leaf pairs with FCL's RSS
//    distance (a lower bound on the triangles' distance), keeps every triangle pair that
//    comes within the margin, overlapping or not, however many separate contacts there are.
//    (fcl::collide's own contacts are not used: FCL reports one per intersecting triangle
//    pair, with the depth of a triangle's vertex below the other triangle's plane — for a
//    256-gon peg pushed 1 um into the bore, 285 contacts with depths from 2e-8 to 7e-6 m —
//    and none for pairs that are close but apart; fcl::distance gives only the nearest
//    pair. Both serve as cross-checks: MeshesIntersect, MeshDistance.)
// 2. Over each face of either part in range, the other part's deepest point: its triangles
//    clipped to the face's region (the face's prism) and the lowest point of the clip below
//    the face's plane — for the other part as a whole, and for each of its sharp curves on
//    its own (a rim against a wall, a mouth edge against a side: AnalyticContact's feature
//    pairs). A point on the side of the region at a sharp convex edge is that edge's contact,
//    not the face's; a point inside the other part counts only where that face is its
//    shallowest way out (the nearest face of that part).
// 3. Local minima over the surface: the faces' values on the graph of faces joined by smooth
//    edges, and the hole part's sharp curves' values along the curve (together with the
//    common normals of convex edges against convex edges, what no face region sees: a rim
//    crossing a mouth edge), each kept by topological persistence — a minimum counts if it
//    lies at least twice the tessellation tolerance below the saddle joining it to a deeper
//    one. Slopes (a face whose neighbour is deeper) and tessellation ripples are no contacts;
//    two real touching points are.
// 4. Clustering into a contact manifold (MeshContactCluster): what remains on the same hole
//    feature (a face patch, a sharp curve or a corner, from the mesh's dihedral angles),
//    within 2.5 local facet spacings of each other (any distance on a planar face: a convex
//    peg's distance to a plane has one minimum) and with normals within
//    cluster_normal_angle, is one contact, again split only by persistence. Of two
//    penetrating ones at the same point but with different normals, the deeper is dropped
//    (a point leaves a body the shallowest way, as AnalyticContact). Each cluster reports
//    its deepest point with the smallest gap and the mean normal of the members around it;
//    a contact whose gap is constant to flat_gap_tolerance over a hole face or along a curve
//    (a face flat on a face, a centred peg's ring against the bore) reports the points that
//    span it — up to 4 on a planar face, 2 along a straight edge, 3 round a ring or arc — so
//    that contact-state classification sees a face, as AnalyticContact reports one.
//
// Feature names: meshes with triangle_features (the tessellations) give the parametric names
// of AnalyticContact ("hole.wall", "hole.edge.mouth", "peg.rim.bottom", "peg.side", ...);
// others give "peg.mesh" and "hole.mesh".
//
// Accuracy: distances between separated meshes are exact (checked against fcl::distance);
// against the true parts, a tessellation moves gaps by up to the tessellation tolerances
// (contact/tessellation.h), and it moves the deepest point of a contact between nearly
// conforming curved surfaces (a peg rim along a bore of nearly its radius) along the contact
// by up to sqrt(2 tol / (curvature difference)): millimetres for a 20 um clearance
// (MeshContactCluster::spread says how far for each contact). Penetration depths are local:
// right while the deepest point lies on a triangle that crosses the surface.
//
// Cost (one core, Release, 256-gons): 1.5-4 ms for a peg in a 20 um bore, whose surfaces
// come within the margin over a wide arc; about 11 ms for a face flat on a face; under a
// microsecond when apart. The analytic model is the fast one.

#include <Eigen/Geometry>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "contact/contact_model.h"
#include "contact/contact_point.h"
#include "contact/tessellation.h"
#include "io/task.h"

namespace finemotion::contact {

struct FclContactOptions {
  // m: how far the meshes may lie from the true surfaces they stand for (peg and hole part
  // together). Minima less than twice this below their saddle are tessellation ripples, not
  // separate contacts; where the gap is within this of a contact's, its true point may lie
  // (MeshContactCluster::spread). 0: estimated from the meshes' fold angles (about
  // TessellationTolerance per curved part).
  double tessellation_tolerance = 0;
  // rad: two neighbouring contacts whose normals differ by more are different contacts (and
  // two penetrating ones at one point, different ways out). Far above the 2 pi / segments
  // between neighbouring facets, far below the 90 deg between a wall and a bottom.
  double cluster_normal_angle = std::numbers::pi / 6;
  // rad: edges whose faces' normals differ by more are sharp (feature curves), others smooth
  // (inside a face patch). Above the fold of a polygon of 18 or more segments.
  double sharp_edge_angle = std::numbers::pi / 9;
  // m: a contact whose gap is constant to this (plus the meshes' own flatness, e.g. the
  // float rounding of STL coordinates) over a planar hole face is a face contact. Far above
  // rounding on centimetre parts (1e-18), below the 3e-10 that a 10 mm rim tilted by 1e-4
  // rad varies across one 256-gon edge.
  double flat_gap_tolerance = 1e-12;

  // Empty if usable, else why not.
  std::string Validate() const;
};

// One contact of the manifold with what it was built from (diagnostics and tests).
struct MeshContactCluster {
  std::vector<ContactPoint> points;  // the deepest point first; more for a face
  int num_feature_pairs = 0;         // contacts found over faces and edges merged into it
  double extent = 0;                 // m: farthest member from the deepest point
  // m: farthest member from the deepest point among those whose gap is within the
  // tessellation tolerance of the deepest's. The true parts' contact point lies within
  // about this (plus one facet) of the reported one: a mesh gap is within the tolerance of
  // the true gap, so the true minimum is where the mesh gap is within it of its minimum.
  double spread = 0;
};

class FclContact final : public ContactModel {
 public:
  // peg_P in the peg frame P, hole_H in the hole frame H (contact/tessellation.h). Throws
  // std::invalid_argument if either mesh is not closed and outward-oriented
  // (DescribeMeshDefect) or the options are invalid.
  FclContact(const TriangleMesh& peg_P, const TriangleMesh& hole_H,
             const FclContactOptions& options = {});
  ~FclContact() override;
  FclContact(FclContact&&) noexcept;
  FclContact& operator=(FclContact&&) noexcept;

  std::vector<ContactPoint> FindContacts(const Eigen::Isometry3d& X_HP,
                                         double margin = kDefaultMargin) const override;

  // The clusters behind FindContacts (whose points are theirs, re-sorted).
  std::vector<MeshContactCluster> FindContactClusters(const Eigen::Isometry3d& X_HP,
                                                      double margin = kDefaultMargin) const;

  // FCL's own answers on the same meshes, for cross-checks: whether any triangles intersect
  // (fcl::collide), and the meshes' distance when they do not (fcl::distance; nullopt when
  // they intersect, where FCL's distance is meaningless). Demand a finite pose.
  bool MeshesIntersect(const Eigen::Isometry3d& X_HP) const;
  std::optional<double> MeshDistance(const Eigen::Isometry3d& X_HP) const;

  // m: the options' tessellation_tolerance, or the estimate when it was 0.
  double tessellation_tolerance() const;

 private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

// The task's peg and hole part tessellated (segments per circle) and wrapped in FclContact,
// with tessellation_tolerance set from TessellationTolerance of the peg and the bore.
// Supports 3D peg-in-hole tasks with any pairing of cylinder / box peg and round / square
// hole; throws std::invalid_argument for others (planar tasks, stacking) and as the
// Tessellate* functions do.
FclContact MakeFclContact(const io::Task& task, int segments = kDefaultSegments);

}  // namespace finemotion::contact
