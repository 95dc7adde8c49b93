#pragma once
// The moment margin of a reference point O for a set of 3D contacts (PHYSICS.md §7, the
// paper's §4.2.2: "the cw/ccw zones of the 2D case are volumes in 3D").
//
// Each contact i has a point P_i, a unit normal n_i pointing onto the peg and a circular
// friction cone of half-angle φ_i about n_i (atan μ, widened by θ_u for a normal that belongs
// to the peg). A unit reaction f in that cone has the moment a · ((P_i − O) × f) = f · v_i
// about the axis a through O, with v_i = a × (P_i − O). Its least value over the cone is
//
//   m_i(O) = |v_i| cos(min(α_i + φ_i, π)),  α_i the angle between n_i and v_i,
//
// the second-order-cone condition of PHYSICS.md §7 in closed form. The margin of O is
// min_i m_i(O): N m per N of reaction, i.e. a lever in metres. It is positive iff every
// reaction in every cone turns the peg about +a through O, and the set of such O is the
// intersection of second-order cones — a convex volume, the certified volume. A line or
// face contact is covered by its end points: m_i is a minimum of functions linear in P_i,
// hence concave, so its least value over a segment is at an end.
//
// For contacts, a and O in one plane, with n_i in that plane, the circular cone's worst
// reaction lies in the plane, and m_i equals the planar margin over the cone's two edges
// (planner/two_point_margin.h); a test checks this.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

namespace finemotion::planner {

struct SpatialContact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, onto the peg
  double half_angle = 0;                              // rad, in [0, π/2)
};

// The least moment about axis `a` (unit) through O of a unit reaction at `contact` (m).
double ContactMomentMargin(const SpatialContact& contact, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& O);
// The same with the cone's half-angle given by its cosine and sine (contact.half_angle is
// not read): |v| cos(α + φ) = (n·v) cos φ − |n × v| sin φ while α + φ ≤ π, else −|v|. No
// trigonometry per contact, for the planner's inner loops.
double ContactMomentMargin(const SpatialContact& contact, double cos_half_angle,
                           double sin_half_angle, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& O);

// min over `contacts` of ContactMomentMargin; +inf for no contact.
double SpatialMomentMargin(std::span<const SpatialContact> contacts, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& O);

}  // namespace finemotion::planner
