#pragma once
// Entry analysis of a peg-in-hole task: which strategy can succeed at all under the task's
// clearance, friction and uncertainty (PHYSICS.md §6-8, docs/entry-zones.md).
//
// Symbols: r peg half-width (radius), R hole half-width (radius), c_r = R - r, mu = tan(phi),
// theta_u orientation uncertainty, delta position uncertainty. All values SI (m, rad).
// The one-point entry condition is a reconstruction (PHYSICS.md §6, marked R): the paper's
// eq. 21 is lost; the simulator is what checks it.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/parts.h"
#include "io/task.h"
#include "planner/whitney.h"

namespace finemotion::planner {

// theta_e = acos(r / R): a peg tilted by |theta| <= theta_e fits through the mouth. Demands
// 0 < r <= R (r == R gives 0).
double CalcEntryAngle(double r, double R);

// Eq. 22, first order: mu' = mu cos(theta_u) - sin(theta_u). May be negative.
double CalcMuPrimeFirstOrder(double mu, double theta_u);

// The guaranteed coefficient for a force commanded in the nominal frame:
// tan(phi - theta_u) = mu' / (cos(theta_u) + mu sin(theta_u)). May be negative.
double CalcMuPrimeExact(double mu, double theta_u);

// (R) One-point window W(theta): the width of the band the lowest corner C of a peg tilted by
// theta must land in for the pivot about the mouth edge to reach upright without a second
// contact. W = 2 (R - r cos(theta)) for theta <= theta_e, 2 sin(theta) sqrt(R^2 - r^2)
// beyond; continuous at theta_e. Demands 0 <= theta < pi/2.
double CalcOnePointWindow(double r, double R, double theta);

// Direct-entry window for a peg whose axis is within theta_u of the hole axis: the largest
// |delta| at which it passes the mouth with no contact, max(0, R - r / cos(theta_u)).
double CalcDirectWindow(double r, double R, double theta_u);

// The same for a box peg in a square hole, which must also fit under a rotation about its
// axis (yaw) up to theta_u: max(0, R - r max(1/cos(theta_u), cos(theta_u) + sin(theta_u))).
// Exact for pure tilt about a side axis and for pure yaw; combined rotations agree to
// second order in theta_u.
double CalcSquareDirectWindow(double r, double R, double theta_u);

// The largest yaw (rotation about the peg axis) at which a box of half-width r fits a square
// hole of half-width R: asin(R / (sqrt(2) r)) - pi/4, or pi/4 when R >= sqrt(2) r.
double CalcSquareYawWindow(double r, double R);

// (R) The one-point strategy: tilt by `tilt`, lower the lowest corner into the mouth until
// the side touches the mouth edge K, set O := K and upright the peg about K.
struct OnePointEntry {
  double tilt = 0;         // rad, commanded tilt theta0 = max(0, phi - theta_u): sticking at
                           // K needs tan(theta0 + theta_u) <= mu
  double window_tilt = 0;  // rad, the tilt W is evaluated at: max(0, phi - 2 theta_u)
  double window = 0;       // m, W(window_tilt)
  double delta_max = 0;    // m, W / 2: the one-point entry zone is |delta| <= delta_max
  bool beyond_entry_angle = false;  // window_tilt > theta_e (the sin branch of W)
};

// Demands 0 < r < R, mu >= 0, 0 <= theta_u < pi/2.
OnePointEntry CalcOnePointEntry(double r, double R, double mu, double theta_u);

enum class EntryClass {
  kDirect,    // |delta| <= direct window: the peg enters with no contact
  kOnePoint,  // |delta| <= delta_max: the one-point strategy enters
  kTwoPoint,  // |delta| < R: the tip lands over the mouth; two-point contact strategy
  kSearch,    // the tip may miss the mouth: the hole must be searched for
};
std::string_view ToString(EntryClass entry_class);

// The position-uncertainty bounds that separate the classes, for one (shape, r, R, mu,
// theta_u). direct <= one_point < two_point always holds.
struct EntryThresholds {
  double direct = 0;     // m
  double one_point = 0;  // m
  double two_point = 0;  // m (= R)
};

// Shared by the task analysis and the zone map, so both label a point the same way.
// `hole_shape` selects the square-hole direct window; the rest use the cylinder forms.
EntryThresholds CalcEntryThresholds(geometry::HoleShape hole_shape, double r, double R, double mu,
                                    double theta_u);

// direct if delta <= direct, else one_point if delta <= one_point, else two_point if
// delta < two_point, else search.
EntryClass Classify(double delta, const EntryThresholds& thresholds);

// What a planar result means for the task's geometry: carried over exactly, approximate, or
// a reconstruction still to be confirmed by simulation.
struct ModelNote {
  std::string quantity;  // JSON key it applies to, e.g. "one_point.delta_max_m"
  std::string status;    // "exact" | "approximate" | "reconstructed"
  std::string why;
};

// Chamfered mouth (PHYSICS.md §8): captured iff |delta| <= chamfer width + c_r; the peg
// slides down the chamfer face only if tan(alpha) > mu (alpha from the top surface).
struct ChamferCapture {
  double width = 0;           // m
  double angle = 0;           // rad
  double capture_window = 0;  // m, width + c_r
  bool captures = false;      // task delta <= capture_window
  bool slides = false;        // tan(angle) > mu_high (worst case)
};

struct EntryOptions {
  // Depth (bottom centre below the mouth) at which the two-point geometry and the jamming
  // diagram are evaluated; default: the hole depth.
  std::optional<double> check_depth;
};

struct EntryAnalysis {
  // The task, as the analysis read it.
  int dimension = 2;
  geometry::PegShape peg_shape = geometry::PegShape::kRectangle;
  geometry::HoleShape hole_shape = geometry::HoleShape::kSlot;
  double peg_radius = 0;               // m, r
  double hole_radius = 0;              // m, R
  double hole_depth = 0;               // m
  double mu_low = 0;                   // used for the one-point guarantee (sticking needs mu)
  double mu_high = 0;                  // used for wedging, jamming and chamfer sliding
  double position_uncertainty = 0;     // m, delta
  double orientation_uncertainty = 0;  // rad, theta_u

  double entry_angle = 0;       // rad, theta_e
  double radial_clearance = 0;  // m, c_r = R - r
  double clearance_ratio = 0;   // c = c_r / R
  double friction_angle = 0;    // rad, phi = atan(mu_low)
  double mu_prime_first_order = 0;
  double mu_prime_exact = 0;
  double direct_window = 0;                // m
  OnePointEntry one_point;                 // with theta_u
  OnePointEntry one_point_no_uncertainty;  // theta_u = 0
  double two_point_bound = 0;              // m, R
  EntryClass classification = EntryClass::kSearch;

  WhitneyChecks whitney;
  std::optional<ChamferCapture> chamfer;  // set iff the hole has a chamfer
  std::optional<double> yaw_window;       // rad, set for a box peg (CalcSquareYawWindow)
  std::vector<ModelNote> notes;
  std::vector<std::string> warnings;  // things the user must know, in plain words
};

// Demands a peg-in-hole task (the loader guarantees its validity). Throws
// std::invalid_argument for a bad option (check_depth not positive and finite).
EntryAnalysis AnalyzeEntry(const io::Task& task, const EntryOptions& options = {});

}  // namespace finemotion::planner
