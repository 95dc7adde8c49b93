#pragma once
// Penetration depth of two convex solids (GJK + EPA, libccd), as the backstop of the exact
// plate models: their feature pairs report each peg point's own nearest way out, which
// understates a pose where a long peg passes right through the thin plate (its bottom
// corners just above the plate's bottom face, its body through the top face, far from any
// feature). The convex pair's true depth — the shortest translation that separates them —
// says how deep such a pose really is.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "contact/contact_point.h"

namespace finemotion::contact {

// A box of square section (half-width `radius`) or a solid cylinder (`radius`), its axis the
// z axis of its frame S from z = 0 to z = length; X_HS places it in the hole frame H.
struct ConvexSolid {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kCylinder;
  double radius = 0;  // m
  double length = 0;  // m
  Eigen::Isometry3d X_HS = Eigen::Isometry3d::Identity();
};

struct ConvexPenetration {
  double depth = 0;                                   // m, > 0
  Eigen::Vector3d nhat_H = Eigen::Vector3d::UnitZ();  // move `moving` along it to separate
  Eigen::Vector3d p_H = Eigen::Vector3d::Zero();      // a point of the overlap (libccd's)
};

// The penetration of `moving` into `fixed`, nullopt when they do not intersect (to libccd's
// tolerance, 1e-12 m). EPA's depth is a lower bound on the true one (the polytope it grows
// lies inside the Minkowski difference), converged to 1e-10 m on polytopes; on cylinders it
// may stop short (500 iterations), still a lower bound. Where EPA sees only a touch although
// GJK found an intersection (exactly coplanar faces), MPR's depth is taken instead. Demands
// positive finite sizes and finite poses.
std::optional<ConvexPenetration> CalcConvexPenetration(const ConvexSolid& fixed,
                                                       const ConvexSolid& moving);

// The plate models' backstop: if the peg and the base plate intersect more deeply than the
// deepest of `contacts` by more than 1 um (or by half again), appends one contact
// "peg.body" / "base.body" with the pair's depth (gap = -depth, normal from the plate into
// the peg, point libccd's) and re-sorts, so that no consumer mistakes a pass-through pose
// for a shallow one. The plate is a disc of `plate_radius`, from z = -plate_depth to 0.
void AddPassThroughContact(const ConvexSolid& peg, double plate_radius, double plate_depth,
                           std::vector<ContactPoint>& contacts);

}  // namespace finemotion::contact
