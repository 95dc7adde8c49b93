#pragma once
// The planar two-point contact of the two-point strategy (PHYSICS.md §6, the paper's Fig. 4)
// and the moment margin of a reference point O there: how far O lies inside the zone Z_cw of
// points about which every admissible contact reaction turns the peg upright.
//
// The configuration, in the hole frame H (x across the slot, y up, the mouth at y = 0): the
// peg tilted counter-clockwise by θ > 0 (its axis leaning toward −x), its bottom-right corner
// A on the wall x = +R, its left side on the mouth edge K = (−R, 0). Whitney's relation
// l tan θ = 2R − r (cos θ + sec θ) ties the tilt to the depth l of the bottom centre
// (planner/whitney.h). Uprighting means turning clockwise.
//
// Margin of O: the smallest clockwise moment about O of a unit force along any edge of the
// two friction cones, −((P − O) × e)_z over the edges e at P ∈ {A, K} (m: N m per N of
// reaction). The cone at A has the wall's normal (−1, 0) and half-angle atan μ; at K the
// normal is the peg side's, (cos θ, sin θ), whose direction the orientation uncertainty
// blurs, so that cone is widened by w ≤ θ_u. A positive margin means O ∈ Z_cw with that much
// room; a negative one how far outside it lies. The margin is the signed distance from O to
// the nearest edge's line of action: independent of how hard the strategy pushes.

#include <Eigen/Core>

namespace finemotion::planner {

struct PlanarTwoPointPose {
  double tilt = 0;                                          // rad, θ > 0
  double depth = 0;                                         // m, l
  Eigen::Vector2d bottom_centre = Eigen::Vector2d::Zero();  // B, m, in H
  Eigen::Vector2d corner = Eigen::Vector2d::Zero();         // A, on x = R
  Eigen::Vector2d edge = Eigen::Vector2d::Zero();           // K = (−R, 0)
  Eigen::Vector2d corner_normal = Eigen::Vector2d::Zero();  // (−1, 0), onto the peg
  Eigen::Vector2d edge_normal = Eigen::Vector2d::Zero();    // (cos θ, sin θ), onto the peg
  bool corner_in_hole = false;                              // A below the mouth
  // O given in the peg frame (origin B, x along the bottom edge, y along the axis), in H.
  Eigen::Vector2d ToHole(const Eigen::Vector2d& p_LO) const;
};

// The pose at depth l (> 0). Demands 0 < r < R.
PlanarTwoPointPose CalcPlanarTwoPointPose(double r, double R, double depth);
// The pose at tilt θ in (0, π/2), from Whitney's relation in closed form (no root to find:
// the form the planner's optimisation samples). Its depth may come out ≤ 0 for a tilt too
// large to fit the mouth; corner_in_hole is then false.
PlanarTwoPointPose CalcPlanarTwoPointPoseAtTilt(double r, double R, double tilt);

// The margin (m) of O (p_LO, in the peg frame) at `pose` for friction μ ≥ 0 and a widening
// w ≥ 0 of the cone at K (rad); half-angles must stay below π/2.
double PlanarTwoPointMargin(const PlanarTwoPointPose& pose, double mu, double widening,
                            const Eigen::Vector2d& p_LO);

}  // namespace finemotion::planner
