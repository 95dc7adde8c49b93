#pragma once
// The 3D contacts of a tilted peg at its first jam in the bore (PHYSICS.md §7; the paper's
// §4.2.2, where the planar two-point case "becomes the three-point case"), and the moment
// margin of a reference point O there (planner/spatial_margin.h).
//
// Frame H: the hole's, z up its axis, the mouth at z = 0. The peg (frame L: origin B at the
// centre of its bottom face, z along its axis) is tilted by θ > 0 about t = d × z, so that
// its axis leans toward −d, d = (cos ψ, sin ψ, 0) the tilt's azimuth ψ; a box peg is also
// turned by a yaw γ about its own axis first. Lowered with that orientation, the peg jams
// at the depth l where no lateral position fits it inside the bore and through the mouth:
// the bottom corners and the mouth-plane section span the bore's width. For a round hole
// the contacts are the planar ones of planner/two_point_margin.h turned by ψ: the bottom
// rim on the wall at +d, the side on the mouth rim at −d (the section is exact for a
// cylinder, Whitney). For a square hole the walls are x = ±R and y = ±R, and which of the
// box's corners and vertical edges take the contact depends on ψ and γ:
//
// - a bottom corner against a wall (corner–face; the wall's normal);
// - a vertical edge against a mouth edge (edge–edge; the normal is perpendicular to both and
//   belongs to the peg, so its cone is widened by θ_u);
// - ties (ψ = 0: a bottom edge on a wall and a face on a mouth edge; ψ = 45°: both walls at
//   once, three or four points) give every touching corner, which covers the line contact
//   (planner/spatial_margin.h).
//
// When the peg is pinned across x only, it may still sit anywhere along y within the bore
// (and the other way round): `slack` in [0, 1] places it in that free interval, and the
// contact points move with it.

#include <Eigen/Core>
#include <array>
#include <span>

#include "planner/spatial_margin.h"

namespace finemotion::planner {

struct SpatialTwoPointPose {
  double tilt = 0;     // rad, θ
  double azimuth = 0;  // rad, ψ
  double yaw = 0;      // rad, γ (box)
  double depth = 0;    // m, l: B below the mouth
  Eigen::Matrix3d R_HL = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_HB = Eigen::Vector3d::Zero();
  Eigen::Vector3d upright_axis = Eigen::Vector3d::UnitY();  // −t: turning about it uprights
  // The contacts, their half-angles unset (SpatialTwoPointMargin sets them); `peg_normal`
  // marks those whose normal belongs to the peg. Fixed storage: the planner evaluates tens
  // of thousands of poses per plan, and a heap allocation each would cost more than the
  // geometry. At most the eight extreme points along each of two axes.
  static constexpr int kMaxContacts = 16;
  std::array<SpatialContact, kMaxContacts> contact;
  std::array<bool, kMaxContacts> peg_normal{};
  int contact_count = 0;
  std::span<const SpatialContact> contacts() const {
    return {contact.data(), static_cast<std::size_t>(contact_count)};
  }
  void AddContact(const SpatialContact& c, bool of_peg) {
    peg_normal[contact_count] = of_peg;
    contact[contact_count++] = c;
  }
  bool fits = true;             // false: the peg's section is wider than the bore at any depth
  bool corners_in_hole = true;  // every bottom corner below the mouth at the jam
  Eigen::Vector3d ToHole(const Eigen::Vector3d& p_LO) const { return p_HB + R_HL * p_LO; }
};

// A cylinder of radius r in a round hole of radius R at tilt θ in (0, π/2), azimuth ψ.
// Demands 0 < r < R.
SpatialTwoPointPose CalcCylinderTwoPointPose(double r, double R, double tilt, double azimuth);

// A box of half-width a in a square hole of half-width R, at tilt θ in (0, π/2), azimuth ψ,
// yaw γ, with `slack` in [0, 1]. Demands 0 < a < R.
SpatialTwoPointPose CalcBoxTwoPointPose(double a, double R, double tilt, double azimuth, double yaw,
                                        double slack);

// The tilt (rad) at which a box tilted about a side (ψ = 0) with yaw γ jams at `depth`
// (> 0): jams are shallower the larger the tilt, so tilts above it jam above that depth.
// Bisection on CalcBoxTwoPointPose. Demands 0 < a < R and a box that fits with that yaw.
double CalcBoxTiltAtJamDepth(double a, double R, double depth, double yaw);

// The margin (m) of O (p_LO, in the peg frame) at `pose` for friction μ ≥ 0, the peg's
// normals' cones widened by w ≥ 0 (rad); half-angles must stay below π/2.
double SpatialTwoPointMargin(const SpatialTwoPointPose& pose, double mu, double widening,
                             const Eigen::Vector3d& p_LO);

}  // namespace finemotion::planner
