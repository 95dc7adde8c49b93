#pragma once
// Internal to contact/: the pieces shared by the exact contacts of a cylinder peg with a part
// that is a solid of revolution about H's z axis — a round hole (cylinder_contact.cc) or a
// disc plate (disc_plate_contact.cc). Both describe the part by its meridian profile; what
// they share is everything on the peg's side of the problem: the peg in H, its rims, the
// one-angle searches (FindTrig2Extrema, FindMinimaSampled), the degenerate-arc spreading and
// the search of an edge circle of the part (a circle about the z axis) against the solid peg
// (AddEdgeContacts), which does not depend on which side of the edge the part's material is.
// Not installed, not part of the public API: names and signatures may change freely.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <vector>

#include "contact/contact_point.h"
#include "geometry/demand.h"

namespace finemotion::contact::detail {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2 * std::numbers::pi;

// A pair whose gap varies by less than this along its angle is a face, ring or arc contact.
// It is the spread of a 10 mm rim tilted by 1e-11 rad: far below the 1e-9 m accuracy we
// promise, far above the ~1e-18 m rounding of 1e-2 m coordinates.
inline constexpr double kFlatTolerance = 1e-13;
// Slack (m) on the boundaries between features: a contact exactly where a face ends must not
// fall between the face and its edge through rounding. Far below any physical length.
inline constexpr double kBoundaryTolerance = 1e-12;
// Two edge candidates closer than this (rad) with the same gap (kBoundaryTolerance) are one
// contact found from both sides of a feature boundary (1e-8 m of edge on a 10 mm hole).
inline constexpr double kSameAngle = 1e-6;
// Bracketed Newton stops when the step is below this fraction of 2 pi (a few ulps).
inline constexpr double kAngleResolution = 4 * std::numeric_limits<double>::epsilon();
inline constexpr int kMaxIterations = 100;
// An arc shorter than this (rad) is reported as its middle point only.
inline constexpr double kMinArc = 1e-9;
// Coefficients of a degree-2 trigonometric polynomial below this fraction of the largest
// one are treated as zero when choosing where to look for roots (the roots are then polished
// on the true polynomial, so only the bracketing uses the rounded-off structure).
inline constexpr double kRelativeZero = 1e-13;
// Samples per turn for the sampled searches (FindMinimaSampled). Their gap functions are
// sums of first and second harmonics under a square root; two extrema closer than 2 pi / 16
// are still separated by the test on the second derivative.
inline constexpr int kSamples = 16;

// Peg feature names (the contract of ContactPoint's peg_feature).
inline constexpr const char* kPegSide = "peg.side";
inline constexpr const char* kPegRimBottom = "peg.rim.bottom";
inline constexpr const char* kPegRimTop = "peg.rim.top";
inline constexpr const char* kPegFaceBottom = "peg.face.bottom";
inline constexpr const char* kPegFaceTop = "peg.face.top";

// The cylinder peg in H.
struct PegModel {
  double radius = 0;
  double length = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();   // bottom centre, in H
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();  // peg x axis, in H
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();  // peg y axis, in H
  Eigen::Vector3d a = Eigen::Vector3d::UnitZ();  // peg axis, in H
};

// The peg's sizes and its frame's axes at X_HP, in H.
inline PegModel MakePegModel(double radius, double length, const Eigen::Isometry3d& X_HP) {
  PegModel peg;
  peg.radius = radius;
  peg.length = length;
  peg.c = X_HP.translation();
  peg.u = X_HP.linear().col(0);
  peg.v = X_HP.linear().col(1);
  peg.a = X_HP.linear().col(2);
  return peg;
}

// A rim: q(psi) = centre + radius (u cos psi + v sin psi).
struct Rim {
  Eigen::Vector3d centre;
  const char* name;
};

// A circle of the part about H's z axis: (radius cos beta, radius sin beta, z).
struct EdgeCircle {
  double radius;
  double z;
  const char* name;
};

ContactPoint MakeContact(const Eigen::Vector3d& p_HC, const Eigen::Vector3d& nhat_H, double gap,
                         const char* peg_feature, const char* hole_feature, bool normal_on_peg);

// sqrt(x^2 + y^2). The lengths here lie far inside (1e-150, 1e150) m, where this is exact
// to an ulp like std::hypot and several times faster.
inline double Hypot(double x, double y) { return std::sqrt(x * x + y * y); }

inline double Wrap(double x) {
  x = std::fmod(x, kTwoPi);
  return x < 0 ? x + kTwoPi : x;
}

inline Eigen::Vector3d RimPoint(const PegModel& peg, const Rim& rim, double psi) {
  return rim.centre + peg.radius * (std::cos(psi) * peg.u + std::sin(psi) * peg.v);
}

// A short list of angles: the extrema of one search (at most one per sample interval), or
// the three points of a ring or an arc. Fixed capacity, so a query allocates nothing for it.
class Angles {
 public:
  Angles() = default;
  Angles(std::initializer_list<double> angles) {
    for (double x : angles) push_back(x);
  }
  void push_back(double x) {
    FM_DEMAND(size_ < kCapacity, "more extrema than sample intervals");
    x_[size_++] = x;
  }
  const double* begin() const { return x_.data(); }
  const double* end() const { return x_.data() + size_; }
  std::size_t size() const { return size_; }

 private:
  static constexpr std::size_t kCapacity = kSamples + 4;
  std::array<double, kCapacity> x_{};
  std::size_t size_ = 0;
};

// Angles spread over the arc {x : cos(x - centre) >= kappa}: none if it is empty, three at
// 120 deg if it is the whole circle, else its two ends and its middle (one point if tiny).
// A kappa a rounding above 1 still yields the tangent point; the caller's boundary tests
// decide whether it is on the feature.
Angles SpreadOverArc(double centre, double kappa);

// Safeguarded Newton for a root of d1 in [lo, hi], d1(lo) and d1(hi) of opposite signs
// (lo_negative: d1(lo) < 0), from `start` if it is inside; derivs(x) returns {d1(x), d2(x)}.
// Newton steps that leave the bracket fall back to bisection, so it always converges.
template <class Derivs>
double SolveBracketed(const Derivs& derivs, double lo, double hi, bool lo_negative,
                      double start = std::numeric_limits<double>::quiet_NaN()) {
  constexpr double kResolution = kAngleResolution * kTwoPi;
  double x = start > lo && start < hi ? start : 0.5 * (lo + hi);
  for (int i = 0; i < kMaxIterations; ++i) {
    const auto [d1, d2] = derivs(x);
    if (d1 == 0) return x;
    if ((d1 < 0) == lo_negative) {
      lo = x;
    } else {
      hi = x;
    }
    const double step = d2 != 0 ? d1 / d2 : std::numeric_limits<double>::infinity();
    // Converged: the Newton step is below the resolution (before the bracket test, which a
    // step onto the bracket's end would fail).
    if (std::abs(step) <= kResolution) return std::clamp(x - step, lo, hi);
    double next = x - step;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= kResolution) return next;
    x = next;
  }
  return x;
}

// Extrema of g(x) = a1 cos x + b1 sin x + a2 cos 2x + b2 sin 2x: the local maxima if
// want_max, else the local minima (at most two of each). See revolved_contact.cc.
Angles FindTrig2Extrema(double a1, double b1, double a2, double b2, bool want_max);

// Trig coefficients of p0 + a1 cos + b1 sin + a2 cos 2x + b2 sin 2x.
struct Trig2 {
  double p0 = 0, a1 = 0, b1 = 0, a2 = 0, b2 = 0;
  double Spread() const { return Hypot(a1, b1) + Hypot(a2, b2); }
};

// |q_xy(psi)|^2 of the rim's points as a Trig2 in psi: their squared distance from H's z axis.
Trig2 RimRadiusSquared(const PegModel& peg, const Rim& rim);

// A sample of a gap function along an angle: its value (m) and the first two derivatives of a
// function with the same minima (the value itself or its square).
struct Sample {
  double gap = 0;
  double d1 = 0;
  double d2 = 0;
};

// The sample angles of FindMinimaSampled and their cosines and sines, computed once.
struct SampleTable {
  std::array<double, kSamples> x{}, cos{}, sin{};
};
const SampleTable& SampleAngles();

// Local minima of a smooth periodic function; f(cos x, sin x) returns its Sample. Returns
// false (and no minima) when the function is flat to kFlatTolerance: the caller reports a
// ring. A sign change of d1 from - to + brackets a minimum; where d1 keeps its sign but d2
// changes sign, d1 has an extremum inside: it is found on d2 (regula falsi, Illinois) and, if
// d1 changes sign there, splits the interval into two brackets.
//
// With split_maxima, a bracket whose root turns out to be a maximum (d2 < 0: the interval
// holds three roots of d1, two minima closer than a sample interval around a maximum, as when
// an edge circle barely cuts across a rim) is split at it and both minima are solved for. The
// disc plate needs it (an edge circle nearly tangent inside a rim's projection); the round
// hole keeps its established behaviour (false) until that is reviewed on its own.
template <class F>
bool FindMinimaSampled(const F& f_cs, Angles* minima, bool split_maxima = false) {
  const SampleTable& table = SampleAngles();
  const auto& x = table.x;
  const auto f = [&](double t) { return f_cs(std::cos(t), std::sin(t)); };
  std::array<Sample, kSamples> s{};
  double lo_gap = std::numeric_limits<double>::infinity(), hi_gap = -lo_gap;
  for (int i = 0; i < kSamples; ++i) {
    s[i] = f_cs(table.cos[i], table.sin[i]);
    lo_gap = std::min(lo_gap, s[i].gap);
    hi_gap = std::max(hi_gap, s[i].gap);
  }
  if (hi_gap - lo_gap <= kFlatTolerance) return false;
  const auto derivs = [&](double t) {
    const Sample at = f(t);
    return std::array<double, 2>{at.d1, at.d2};
  };
  constexpr double kStep = kTwoPi / kSamples;
  for (int i = 0; i < kSamples; ++i) {
    const Sample& a = s[i];
    const Sample& b = s[(i + 1) % kSamples];
    const double lo = x[i], hi = x[i] + kStep;
    if (a.d1 < 0 && b.d1 >= 0) {
      const double root = b.d1 == 0 ? hi : SolveBracketed(derivs, lo, hi, true);
      if (!split_maxima || b.d1 == 0 || !(f(root).d2 < 0)) {
        minima->push_back(root);
        continue;
      }
      // A maximum: d1 > 0 just before it and < 0 just after, so [lo, root) and (root, hi] each
      // bracket a minimum. Step away from it until d1 shows that sign (a simple root: at once).
      for (const double dir : {-1.0, 1.0}) {
        const double room = dir < 0 ? root - lo : hi - root;
        for (double step = 1e-9 * kStep; step < room; step *= 8) {
          const double t = root + dir * step;
          const double d1 = f(t).d1;
          if (dir < 0 && d1 > 0) {
            minima->push_back(SolveBracketed(derivs, lo, t, true));
            break;
          }
          if (dir > 0 && d1 < 0) {
            minima->push_back(SolveBracketed(derivs, t, hi, true));
            break;
          }
        }
      }
      continue;
    }
    if ((a.d1 < 0) != (b.d1 < 0) || (a.d2 < 0) == (b.d2 < 0)) continue;
    // d1 keeps its sign and has an extremum inside: locate it on d2, stopping as soon as d1
    // changes sign (that point splits the interval), as soon as d1 is too far from zero to
    // reach it within the remaining bracket (where |d2| stays below its larger end value, d2
    // being monotone around its simple root), or once the extremum is pinned to 1e-12 rad (two
    // roots of d1 closer than that bound a bump far below any gap that matters).
    double l = lo, h = hi, fl = a.d2, fh = b.d2, m = lo, dm = a.d1;
    const double d2_bound = std::max(std::abs(a.d2), std::abs(b.d2));  // fl, fh get halved
    int side = 0;
    for (int it = 0; it < kMaxIterations && h - l > 1e-12; ++it) {
      m = (l * fh - h * fl) / (fh - fl);
      if (!(m > l && m < h)) m = 0.5 * (l + h);
      const Sample at = f(m);
      const double fm = at.d2;
      dm = at.d1;
      if ((dm < 0) != (a.d1 < 0)) break;
      if (std::abs(dm) > 2 * d2_bound * (h - l)) break;
      if ((fm < 0) == (fl < 0)) {
        l = m, fl = fm;
        if (side == -1) fh *= 0.5;
        side = -1;
      } else {
        h = m, fh = fm;
        if (side == 1) fl *= 0.5;
        side = 1;
      }
    }
    if ((dm < 0) == (a.d1 < 0)) continue;  // d1 does not reach zero: no extremum here
    // Two roots of d1; the minimum is the one where d1 goes from - to +.
    if (a.d1 < 0) {
      minima->push_back(SolveBracketed(derivs, lo, m, true));
    } else {
      minima->push_back(SolveBracketed(derivs, m, hi, true));
    }
  }
  return true;
}

// The contacts of an edge circle of the part with the solid peg, gap < margin, appended to
// *out (PHYSICS.md §10, "mouth edge against side"): the edge point against the peg's side
// (minima of its distance from the axis), its bottom and top faces (the edge point highest or
// lowest along the axis, or the arc under a level face) and its rims (the two circles'
// closest approach). normal_on_peg is true for all of them. An edge point inside the peg is
// pushed out the nearest way (the peg is convex), except near a rim, where it is the circles'
// closest approach with a negative gap. Duplicates found from both sides of a boundary between
// peg pieces are kept once.
// split_maxima: the edge-against-rim search also splits brackets at maxima (FindMinimaSampled)
// and searches next to each crossing of the edge with the peg's cylinder, where near the rim's
// plane the distance has a minimum only about |h| / R wide that 16 samples cannot resolve.
// The disc plate needs it; the round hole keeps false (its behaviour as it was).
void AddEdgeContacts(const PegModel& peg, double margin, const EdgeCircle& edge,
                     std::vector<ContactPoint>* out, bool split_maxima = false);

// Removes contacts found twice: the same features, point and gap to kBoundaryTolerance (two
// candidates of one feature pair that meet at one point), keeping the first.
void RemoveDuplicateContacts(std::vector<ContactPoint>* contacts);

}  // namespace finemotion::contact::detail
