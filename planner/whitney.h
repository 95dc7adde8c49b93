#pragma once
// Classic quasi-static results of Whitney's peg-in-hole analysis (PHYSICS.md §8), used as
// cross-checks of the entry analysis. d = 2r, D = 2R, l insertion depth, theta tilt.
//
// Two-point contact here: the peg, tilted by theta, touches one wall with its bottom corner
// and the opposite mouth edge K with its side. "Depth" l is how far the centre of the
// peg's bottom face is below the mouth. These relations are exact for a planar peg and for a
// cylinder in its plane of tilt (the diametral section of a cylinder is the planar peg).

#include <Eigen/Core>
#include <array>
#include <optional>

namespace finemotion::planner {

struct TwoPointContact {
  double tilt = 0;              // rad, theta
  double depth = 0;             // m, l: bottom centre below the mouth
  double contact_length = 0;    // m, s: from the bottom of the side to K, along the side
  double corner_depth = 0;      // m, the touching bottom corner below the mouth
  bool corner_in_hole = false;  // corner_depth >= 0: a real two-point contact
};

// The tilt at which a peg at depth l is in two-point contact: the root of
// l tan(theta) = 2R - r (cos(theta) + sec(theta)) in (0, pi/2) (unique: the left side is
// increasing). Demands 0 < r < R and l >= 0 finite.
TwoPointContact CalcTwoPointContactAtDepth(double r, double R, double depth);

// The depth at which a peg tilted by theta meets two-point contact, from the same relation;
// nullopt for theta == 0 (it never does). Demands 0 <= theta < pi/2.
std::optional<TwoPointContact> CalcTwoPointContactAtTilt(double r, double R, double theta);

// Wedging: possible iff l / D < mu at two-point contact. Small-angle form of the onset:
// two-point contact with l/D < mu happens for an initial tilt theta > c / mu.
struct WedgingCheck {
  double max_depth = 0;   // m, mu D: two-point contact shallower than this can wedge
  double onset_tilt = 0;  // rad, c / mu (small angle); +inf-free: demands mu > 0
};
// Demands mu > 0, 0 < r < R.
WedgingCheck CalcWedgingCheck(double r, double R, double mu);
bool CanWedge(double depth, double R, double mu);

// Jamming diagram in (F_x/F_z, M/(r F_z)) at depth l: lambda = l / (mu d); no jam iff
// |F_x/F_z| < 1/mu and |M/(r F_z) + mu (1 + lambda) F_x/F_z| < lambda. A parallelogram.
struct JammingDiagram {
  double mu = 0;
  double lambda = 0;
  // Counter-clockwise: (1/mu, -(2 lambda + 1)), (1/mu, -1), (-1/mu, 2 lambda + 1), (-1/mu, 1).
  std::array<Eigen::Vector2d, 4> vertices;
};
// Demands mu > 0, r > 0, depth >= 0.
JammingDiagram CalcJammingDiagram(double r, double mu, double depth);
// True iff (fx_over_fz, m_over_r_fz) lies strictly inside the no-jam region.
bool IsJamFree(const JammingDiagram& diagram, double fx_over_fz, double m_over_r_fz);

// The checks reported with an entry analysis.
struct WhitneyChecks {
  double check_depth = 0;                              // m, where the two below are evaluated
  TwoPointContact at_check_depth;                      // the two-point tilt at check_depth
  std::optional<TwoPointContact> at_tilt_uncertainty;  // a peg tilted by theta_u
  std::optional<WedgingCheck> wedging;                 // unset when mu_high == 0 (no wedging)
  bool can_wedge_at_tilt_uncertainty = false;
  std::optional<JammingDiagram> jamming;  // at check_depth; unset when mu_high == 0
};

}  // namespace finemotion::planner
