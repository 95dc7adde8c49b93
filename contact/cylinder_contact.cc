// Exact contacts of a cylinder peg with a round hole (PHYSICS.md §10), in the hole frame H.
//
// The hole part's surface, cut by any half-plane through the hole axis (a meridian), is a
// polyline in (rho, z) = (distance from the axis, height): the top surface z = 0 for
// rho >= R + w, the chamfer face from (R + w, 0) down to (R, -h_c) (h_c = w tan(alpha)), the
// wall rho = R down to z = -depth and the bottom z = -depth for rho <= R. Its two convex
// corners are the edge circles ("hole.edge.chamfer" at R + w, "hole.edge.mouth" at R).
// The peg is convex, so every local minimum of the distance between the two solids is one
// of these feature pairs, each a search over one angle:
//
//   * a peg rim (bottom or top circle) against a hole face: the rim point psi that is a local
//     minimum of that face's gap, kept when its foot lies on the face (within the face's
//     "strip"). Plane faces (top, bottom): the gap is a first harmonic in psi, one minimum in
//     closed form. Wall: the gap R - |q_xy| is smallest where |q_xy|^2, a trigonometric
//     polynomial of degree 2, is largest: all its extrema come from the quadrant structure
//     of its derivative (FindTrig2Extrema), then a bracketed Newton polish. Chamfer: the gap
//     to the cone cos(alpha) (z + h_c) - sin(alpha) (rho - R) is not polynomial; its minima
//     are bracketed on 16 samples of its first and second derivative, then polished.
//   * a hole edge circle against the peg: e(beta) on the edge, its signed distance to the
//     solid peg, which is the side's (rho_a - r, with rho_a^2 again of degree 2 in beta), a
//     face's (a first harmonic) or a rim's (edge against rim: the two circles' distance,
//     bracketed like the chamfer). normal_on_peg is true for all of them: their normal is
//     the peg surface's (side, face), or depends on the peg's rim as much as on the edge
//     (edge against rim, where widening the friction cone by theta_u is the safe choice).
//
// A candidate only counts when its foot lies on the feature it was computed for; a foot
// exactly on a boundary belongs to both sides (kBoundaryTolerance).
//
// Penetration (gap < 0: a pose the simulator reaches only by rounding, or one a user asks
// about) is reported as the nearest way out, never the far side of the wall: a rim point
// inside the hole part goes out through its own face if that is the nearest, else through the
// nearest surface point when that is at least half as deep (near the edge between two faces,
// kNearEdgeRatio), or through the bottom corner circle when buried under it; an edge point
// inside the peg likewise through the nearest side or face, and near a rim as the two circles'
// closest approach with a negative gap, so that an edge-against-rim contact carries on through
// zero. Every value is finite; a penetration deeper than the distance to another feature may be
// reported only in part (the contact command refuses poses more than 1 um deep).
//
// Degenerate contacts: when a pair's gap is constant along the angle to kFlatTolerance (an
// upright peg's face on a plane or on an edge, a peg centred on the axis against the wall,
// the chamfer or an edge), the contact is a ring or an arc and is reported as three points:
// at 0, 120 and 240 deg of the angle for a full ring, the two ends and the middle for an arc.
//
// Accuracy: every gap is evaluated at the end directly from the contact geometry in H
// (coordinates of 1e-2 m, rounding ~1e-18 m); only the location of the minimum comes from
// the searches, and a location error of d psi changes a gap at its minimum by O(d psi^2).

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "contact/analytic_contact.h"
#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;

// A pair whose gap varies by less than this along its angle is a face, ring or arc contact.
// It is the spread of a 10 mm rim tilted by 1e-11 rad: far below the 1e-9 m accuracy we
// promise, far above the ~1e-18 m rounding of 1e-2 m coordinates.
constexpr double kFlatTolerance = 1e-13;
// Slack (m) on the boundaries between features: a contact exactly where a face ends must not
// fall between the face and its edge through rounding. Far below any physical length.
constexpr double kBoundaryTolerance = 1e-12;
// Two edge candidates closer than this (rad) with the same gap (kBoundaryTolerance) are one
// contact found from both sides of a feature boundary (1e-8 m of edge on a 10 mm hole).
constexpr double kSameAngle = 1e-6;
// Bracketed Newton stops when the step is below this fraction of 2 pi (a few ulps).
constexpr double kAngleResolution = 4 * std::numeric_limits<double>::epsilon();
constexpr int kMaxIterations = 100;
// A penetrating candidate of one feature that another feature beats as the way out, by less
// than this factor, is near the edge between them and is pushed out the nearest way (see
// AddRimFaceContact). Any factor above 1 closes the gap in coverage at the edge; 2 keeps
// candidates that are plainly the other feature's (a rim 5 mm under the top plane, 1e-10 m
// into the wall) out.
constexpr double kNearEdgeRatio = 2;
// An arc shorter than this (rad) is reported as its middle point only.
constexpr double kMinArc = 1e-9;
// Coefficients of a degree-2 trigonometric polynomial below this fraction of the largest
// one are treated as zero when choosing where to look for roots (the roots are then polished
// on the true polynomial, so only the bracketing uses the rounded-off structure).
constexpr double kRelativeZero = 1e-13;
// Samples per turn for the chamfer and edge-against-rim searches. Their gap functions are
// sums of first and second harmonics under a square root; two extrema closer than 2 pi / 16
// are still separated by the test on the second derivative (FindMinimaSampled).
constexpr int kSamples = 16;

// Feature names (the contract of ContactPoint's peg_feature / hole_feature).
constexpr const char* kPegSide = "peg.side";
constexpr const char* kPegRimBottom = "peg.rim.bottom";
constexpr const char* kPegRimTop = "peg.rim.top";
constexpr const char* kPegFaceBottom = "peg.face.bottom";
constexpr const char* kPegFaceTop = "peg.face.top";
constexpr const char* kHoleWall = "hole.wall";
constexpr const char* kHoleBottom = "hole.bottom";
constexpr const char* kHoleTop = "hole.top";
constexpr const char* kHoleChamfer = "hole.chamfer";
constexpr const char* kHoleEdgeMouth = "hole.edge.mouth";
constexpr const char* kHoleEdgeChamfer = "hole.edge.chamfer";

struct HoleModel {
  double radius = 0;      // R, the bore
  double depth = 0;       // bottom at z = -depth
  double chamfer = 0;     // w, horizontal width (0: sharp mouth)
  double drop = 0;        // h_c = w tan(alpha): the bore starts at z = -h_c
  double top_radius = 0;  // R + w: the top surface starts there
  double sin_alpha = 0;   // chamfer face angle from the top surface
  double cos_alpha = 1;
  double face_length = 0;  // length of the chamfer face along a meridian
  bool chamfered = false;
};

struct PegModel {
  double radius = 0;
  double length = 0;
  Vector3d c = Vector3d::Zero();   // bottom centre, in H
  Vector3d u = Vector3d::UnitX();  // peg x axis, in H
  Vector3d v = Vector3d::UnitY();  // peg y axis, in H
  Vector3d a = Vector3d::UnitZ();  // peg axis, in H
};

struct Query {
  HoleModel hole;
  PegModel peg;
  double margin = 0;
};

// A rim: q(psi) = centre + radius (u cos psi + v sin psi).
struct Rim {
  Vector3d centre;
  const char* name;
};

ContactPoint MakeContact(const Vector3d& p_HC, const Vector3d& nhat_H, double gap,
                         const char* peg_feature, const char* hole_feature, bool normal_on_peg) {
  ContactPoint contact;
  contact.p_HC = p_HC;
  contact.nhat_H = nhat_H;
  contact.gap = gap;
  contact.peg_feature = peg_feature;
  contact.hole_feature = hole_feature;
  contact.normal_on_peg = normal_on_peg;
  return contact;
}

// sqrt(x^2 + y^2). The lengths here lie far inside (1e-150, 1e150) m, where this is exact
// to an ulp like std::hypot and several times faster.
double Hypot(double x, double y) { return std::sqrt(x * x + y * y); }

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

Vector3d RimPoint(const Query& query, const Rim& rim, double psi) {
  return rim.centre +
         query.peg.radius * (std::cos(psi) * query.peg.u + std::sin(psi) * query.peg.v);
}

double Wrap(double x) {
  x = std::fmod(x, kTwoPi);
  return x < 0 ? x + kTwoPi : x;
}

// Angles spread over the arc {x : cos(x - centre) >= kappa}: none if it is empty, three at
// 120 deg if it is the whole circle, else its two ends and its middle (one point if tiny).
// A kappa a rounding above 1 still yields the tangent point; the caller's boundary tests
// decide whether it is on the feature.
Angles SpreadOverArc(double centre, double kappa) {
  if (kappa > 1 + 1e-12) return {};
  if (kappa <= -1) return {centre, centre + kTwoPi / 3, centre + 2 * kTwoPi / 3};
  const double half = std::acos(std::min(kappa, 1.0));
  if (half < kMinArc) return {centre};
  return {centre - half, centre, centre + half};
}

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
// want_max, else the local minima (at most two of each).
//
// Rotating x = xi + phi0 (2 phi0 = atan2(b2, a2)) gives g = P cos xi + Q sin xi + K cos 2xi,
// K >= 0, and g'(xi) = -P sin xi + Q cos xi - 2 K sin 2xi. Inside an open quadrant,
// g' / (sin xi cos xi) = -P / cos xi + Q / sin xi - 4K is monotone in the two quadrants where
// its two terms have opposite convexity (one root each: the global maximum and minimum), is
// concave and negative in one quadrant (no root) and convex in the last, where it has two
// roots iff 4K > (|P|^(2/3) + |Q|^(2/3))^(3/2) (the astroid: Joachimsthal's classic count of
// normals from a point to an ellipse) split at tan xi* = cbrt(-Q / P). Every root is thus
// bracketed and polished by SolveBracketed; P = 0 or Q = 0 have closed forms.
Angles FindTrig2Extrema(double a1, double b1, double a2, double b2, bool want_max) {
  const double K = Hypot(a2, b2);
  const double phi0 = K > 0 ? 0.5 * std::atan2(b2, a2) : 0.0;
  const double cp = std::cos(phi0), sp = std::sin(phi0);
  double P = a1 * cp + b1 * sp;
  double Q = -a1 * sp + b1 * cp;
  double k = K;
  const double scale = std::abs(P) + std::abs(Q) + 4 * k;
  if (scale == 0) return {};
  if (std::abs(P) < kRelativeZero * scale) P = 0;
  if (std::abs(Q) < kRelativeZero * scale) Q = 0;
  if (4 * k < kRelativeZero * scale) k = 0;

  const auto derivs = [&](double xi) {
    const double s = std::sin(xi), c = std::cos(xi);
    const double s2 = 2 * s * c, c2 = c * c - s * s;
    return std::array<double, 2>{-P * s + Q * c - 2 * k * s2, -P * c - Q * s - 4 * k * c2};
  };
  const auto d1 = [&](double xi) { return derivs(xi)[0]; };
  const auto d2 = [&](double xi) { return derivs(xi)[1]; };

  Angles roots;  // in xi
  if (k == 0) {
    // g = sqrt(P^2 + Q^2) cos(xi - atan2(Q, P)).
    const double top = std::atan2(Q, P);
    roots = {top, top + kPi};
  } else if (P == 0 && Q == 0) {
    roots = {0, kPi / 2, kPi, 3 * kPi / 2};
  } else if (P == 0) {
    // g' = cos xi (Q - 4K sin xi).
    roots = {kPi / 2, 3 * kPi / 2};
    const double s = Q / (4 * k);
    if (std::abs(s) < 1) roots.push_back(std::asin(s)), roots.push_back(kPi - std::asin(s));
  } else if (Q == 0) {
    // g' = -sin xi (P + 4K cos xi).
    roots = {0, kPi};
    const double c = -P / (4 * k);
    if (std::abs(c) < 1) roots.push_back(std::acos(c)), roots.push_back(-std::acos(c));
  } else {
    // Newton starts from the extrema of the first harmonic alone, exact for K = 0 and each
    // in one of the two monotone quadrants.
    const double first = std::atan2(Q, P);
    const auto start_in = [&](double lo) {
      for (const double x : {first, first + kPi}) {
        const double t = lo + Wrap(x - lo);
        if (t < lo + kPi / 2) return t;
      }
      return lo + kPi / 4;
    };
    // g' at the quadrant boundaries 0, pi/2, pi, 3pi/2 is exactly Q, -P, -Q, P.
    const std::array<double, 5> at_boundary = {Q, -P, -Q, P, Q};
    const double astroid = std::pow(std::cbrt(P * P) + std::cbrt(Q * Q), 1.5);
    for (int quadrant = 0; quadrant < 4; ++quadrant) {
      const double lo = quadrant * kPi / 2, hi = lo + kPi / 2;
      const double g_lo = at_boundary[quadrant], g_hi = at_boundary[quadrant + 1];
      if ((g_lo < 0) != (g_hi < 0)) {
        // A monotone quadrant. Only solve for the kind we want: g' > 0 before a maximum.
        if ((g_lo > 0) == want_max) {
          roots.push_back(SolveBracketed(derivs, lo, hi, g_lo < 0, start_in(lo)));
        }
        continue;
      }
      const double sc = quadrant == 0 || quadrant == 3 ? 1.0 : -1.0;  // sign of cos xi
      const double ss = quadrant < 2 ? 1.0 : -1.0;                    // sign of sin xi
      const bool convex = -P * sc > 0 && Q * ss > 0;
      if (!convex || !(4 * k > astroid)) continue;
      const double mid = std::atan2(ss * std::cbrt(std::abs(Q)), sc * std::cbrt(std::abs(P)));
      const double split = lo + Wrap(mid - lo);  // the same angle, inside [lo, hi]
      const double g_mid = d1(split);
      if ((g_mid < 0) == (g_lo < 0)) continue;  // a double root, lost in rounding
      // Two roots: one in [lo, split], one in [split, hi]; a maximum where g' goes + to -.
      if ((g_lo > 0) == want_max) {
        roots.push_back(SolveBracketed(derivs, lo, split, g_lo < 0));
      } else {
        roots.push_back(SolveBracketed(derivs, split, hi, g_mid < 0));
      }
    }
    Angles shifted;
    for (double xi : roots) shifted.push_back(xi + phi0);
    return shifted;
  }

  // Closed-form roots: keep those of the wanted kind. The sign of g'' decides, except where
  // two roots merge (g'' = 0): there g' changes sign iff the root is an extremum.
  Angles kept;
  constexpr double kProbe = 1e-4;  // rad, to classify a degenerate root by g' beside it
  for (double xi : roots) {
    double curvature = d2(xi);
    if (std::abs(curvature) <= 1e-9 * scale) {
      const double before = d1(xi - kProbe), after = d1(xi + kProbe);
      if ((before < 0) == (after < 0)) continue;  // an inflection, not an extremum
      curvature = after - before;
    }
    if ((curvature < 0) != want_max) continue;
    const double x = xi + phi0;
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](double y) {
      return std::abs(std::remainder(x - y, kTwoPi)) < 1e-12;
    });
    if (!duplicate) kept.push_back(x);
  }
  return kept;
}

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

const SampleTable& Samples() {
  static const SampleTable table = [] {
    SampleTable t;
    for (int i = 0; i < kSamples; ++i) {
      t.x[i] = kTwoPi * i / kSamples;
      t.cos[i] = std::cos(t.x[i]);
      t.sin[i] = std::sin(t.x[i]);
    }
    return t;
  }();
  return table;
}

// Local minima of a smooth periodic function; f(cos x, sin x) returns its Sample. Returns
// false (and no minima) when the function is flat to kFlatTolerance: the caller reports a
// ring. A sign change of d1 from - to + brackets a minimum; where d1 keeps its sign but d2
// changes sign, d1 has an extremum inside: it is found on d2 (regula falsi, Illinois) and, if
// d1 changes sign there, splits the interval into two brackets.
template <class F>
bool FindMinimaSampled(const F& f_cs, Angles* minima) {
  const SampleTable& table = Samples();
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
      minima->push_back(b.d1 == 0 ? hi : SolveBracketed(derivs, lo, hi, true));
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

// ---- The hole's side: its faces in the meridian (rho, z) -------------------------------

enum class HoleFace { kTop, kChamfer, kWall, kBottom };

// The nearest point of one face patch to the meridian point (rho, z), and its distance.
struct PatchFoot {
  double rho = 0;
  double z = 0;
  double distance = 0;
};

PatchFoot NearestOnPatch(const HoleModel& hole, HoleFace face, double rho, double z) {
  PatchFoot f;
  switch (face) {
    case HoleFace::kTop: f.rho = std::max(rho, hole.top_radius), f.z = 0; break;
    case HoleFace::kWall: f.rho = hole.radius, f.z = std::clamp(z, -hole.depth, -hole.drop); break;
    case HoleFace::kBottom: f.rho = std::min(rho, hole.radius), f.z = -hole.depth; break;
    case HoleFace::kChamfer: {
      const double dx = hole.top_radius - hole.radius, dz = hole.drop;
      const double t = std::clamp(
          ((rho - hole.radius) * dx + (z + hole.drop) * dz) / (dx * dx + dz * dz), 0.0, 1.0);
      f.rho = hole.radius + t * dx, f.z = -hole.drop + t * dz;
      break;
    }
  }
  f.distance = Hypot(rho - f.rho, z - f.z);
  return f;
}

// Whether the foot of the meridian point (rho, z) on the face's surface lies on the face.
bool InStrip(const HoleModel& hole, HoleFace face, double rho, double z) {
  constexpr double tol = kBoundaryTolerance;
  switch (face) {
    case HoleFace::kTop: return rho >= hole.top_radius - tol;
    case HoleFace::kBottom: return rho <= hole.radius + tol;
    case HoleFace::kWall: return z >= -hole.depth - tol && z <= -hole.drop + tol;
    case HoleFace::kChamfer: {
      // Position of the foot along the face, from the bore edge up to the chamfer edge.
      const double along = (rho - hole.radius) * hole.cos_alpha + (z + hole.drop) * hole.sin_alpha;
      return along >= -tol && along <= hole.face_length + tol;
    }
  }
  return false;
}

const char* FaceName(HoleFace face) {
  switch (face) {
    case HoleFace::kTop: return kHoleTop;
    case HoleFace::kChamfer: return kHoleChamfer;
    case HoleFace::kWall: return kHoleWall;
    case HoleFace::kBottom: return kHoleBottom;
  }
  return "";
}

// Whether the meridian point (rho, z) is inside the hole part (strictly).
bool InsideHolePart(const HoleModel& hole, double rho, double z) {
  if (!(z < 0)) return false;
  if (z < -hole.depth) return true;
  const double bore =
      z <= -hole.drop ? hole.radius : hole.radius + hole.chamfer * (z + hole.drop) / hole.drop;
  return rho > bore;
}

// Adds the contact of rim point q with a hole face, given the gap and unit normal of the
// face's surface at q (plane, cylinder or cone: exact where q's foot lies on the face).
// In free space the point counts when its foot lies on the face. Inside the hole part it is
// pushed out the nearest way: through this face if it is the nearest, else through the
// nearest point of the hole's surface if that is at least half as deep (the point is near the
// edge between the two faces, where the other face's own search has no minimum), or through
// the corner circle for a rim buried under the bottom corner. A candidate far deeper under its
// own face than under another belongs to the other face's search and is dropped.
void AddRimFaceContact(const Query& query, HoleFace face, const Vector3d& q, double gap,
                       const Vector3d& n, const char* rim_name, std::vector<ContactPoint>* out) {
  if (!(gap < query.margin)) return;
  const HoleModel& hole = query.hole;
  const double rho = q.head<2>().norm();
  const bool in_strip = InStrip(hole, face, rho, q.z());
  const auto add_own = [&] {
    out->push_back(MakeContact(q - gap * n, n, gap, rim_name, FaceName(face), false));
  };
  if (gap >= 0 || !InsideHolePart(hole, rho, q.z())) {
    // Outside the hole part a negative gap is rounding on the face, or the face's surface
    // extended beyond the face (the top plane over the bore), which is no contact.
    if (in_strip && gap >= -kBoundaryTolerance) add_own();
    return;
  }
  HoleFace nearest = face;
  PatchFoot best = NearestOnPatch(hole, face, rho, q.z());
  for (const HoleFace other :
       {HoleFace::kTop, HoleFace::kChamfer, HoleFace::kWall, HoleFace::kBottom}) {
    if (other == face || (other == HoleFace::kChamfer && !hole.chamfered)) continue;
    const PatchFoot foot = NearestOnPatch(hole, other, rho, q.z());
    if (foot.distance < best.distance - kBoundaryTolerance) nearest = other, best = foot;
  }
  if (nearest == face && in_strip) {
    add_own();
    return;
  }
  if (nearest != face && !(in_strip && -gap <= kNearEdgeRatio * best.distance)) return;
  const Vector3d radial = rho > 0 ? Vector3d(q.x() / rho, q.y() / rho, 0) : Vector3d::UnitX();
  const Vector3d p(best.rho * radial.x(), best.rho * radial.y(), best.z);
  const double depth = (p - q).norm();
  if (!(depth > 0)) return;
  out->push_back(MakeContact(p, (p - q) / depth, -depth, rim_name, FaceName(nearest), false));
}

// ---- Rim against the hole faces --------------------------------------------------------

// Trig coefficients of |q_xy(psi)|^2 = p0 + a1 cos + b1 sin + a2 cos 2psi + b2 sin 2psi.
struct Trig2 {
  double p0 = 0, a1 = 0, b1 = 0, a2 = 0, b2 = 0;
  double Spread() const { return Hypot(a1, b1) + Hypot(a2, b2); }
};

Trig2 RimRadiusSquared(const Query& query, const Rim& rim) {
  const double r = query.peg.radius;
  const Eigen::Vector2d c = rim.centre.head<2>();
  const Eigen::Vector2d u = query.peg.u.head<2>(), v = query.peg.v.head<2>();
  Trig2 t;
  t.p0 = c.squaredNorm() + r * r * (u.squaredNorm() + v.squaredNorm()) / 2;
  t.a1 = 2 * r * c.dot(u);
  t.b1 = 2 * r * c.dot(v);
  t.a2 = r * r * (u.squaredNorm() - v.squaredNorm()) / 2;
  t.b2 = r * r * u.dot(v);
  return t;
}

// The bottom (z = -depth) or top (z = 0) plane: the rim's lowest point, or its arc over the
// face when the rim is level.
void AddRimPlaneContacts(const Query& query, const Rim& rim, HoleFace face,
                         std::vector<ContactPoint>* out) {
  const HoleModel& hole = query.hole;
  const double r = query.peg.radius;
  const double plane_z = face == HoleFace::kTop ? 0.0 : -hole.depth;
  const double zc = r * query.peg.u.z(), zs = r * query.peg.v.z();
  const double spread = Hypot(zc, zs);
  if (rim.centre.z() - spread - plane_z >= query.margin) return;
  const double rho_c = rim.centre.head<2>().norm();
  if (face == HoleFace::kTop && rho_c + r < hole.top_radius - kBoundaryTolerance) return;
  // Off the bottom face entirely, the rim only matters when it is under the bottom corner.
  if (face == HoleFace::kBottom && rho_c - r > hole.radius + kBoundaryTolerance &&
      rim.centre.z() - spread >= -hole.depth) {
    return;
  }

  Angles angles;
  if (spread > kFlatTolerance) {
    angles = {std::atan2(-zs, -zc)};  // the lowest rim point
  } else {
    // Level rim: the arc of it over the face, from |q_xy|^2 = p0 + m cos(psi - psi_c).
    const Trig2 t = RimRadiusSquared(query, rim);
    const double m = Hypot(t.a1, t.b1);
    const double psi_c = std::atan2(t.b1, t.a1);
    const double inf = std::numeric_limits<double>::infinity();
    if (face == HoleFace::kTop) {
      const double excess = hole.top_radius * hole.top_radius - t.p0;
      angles = SpreadOverArc(psi_c, m > 0 ? excess / m : (excess > 0 ? inf : -inf));
    } else {
      const double excess = t.p0 - hole.radius * hole.radius;
      angles = SpreadOverArc(psi_c + kPi, m > 0 ? excess / m : (excess > 0 ? inf : -inf));
    }
  }
  for (double psi : angles) {
    const Vector3d q = RimPoint(query, rim, psi);
    AddRimFaceContact(query, face, q, q.z() - plane_z, Vector3d::UnitZ(), rim.name, out);
  }
}

// Unit vector from the rim point toward the hole axis, horizontal.
Vector3d Inward(const Vector3d& q, double rho) {
  if (rho > 0) return Vector3d(-q.x() / rho, -q.y() / rho, 0);
  return -Vector3d::UnitX();  // on the axis: any direction; such a point is far from a wall
}

void AddRimWallContacts(const Query& query, const Rim& rim, std::vector<ContactPoint>* out) {
  const HoleModel& hole = query.hole;
  const double r = query.peg.radius;
  const double z_spread = r * Hypot(query.peg.u.z(), query.peg.v.z());
  // Above the bore there is no wall; a rim wholly below it can still be under the bottom
  // corner (AddRimFaceContact), so only the radial bound culls there.
  if (rim.centre.z() - z_spread > -hole.drop + kBoundaryTolerance) return;
  if (rim.centre.head<2>().norm() + r <= hole.radius - query.margin) return;

  const Trig2 t = RimRadiusSquared(query, rim);
  Angles angles;
  if (t.Spread() <= kFlatTolerance * std::sqrt(t.p0)) {
    angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};  // centred, level: the rim is a ring on the wall
  } else {
    angles = FindTrig2Extrema(t.a1, t.b1, t.a2, t.b2, /*want_max=*/true);
  }
  for (double psi : angles) {
    const Vector3d q = RimPoint(query, rim, psi);
    const double rho = q.head<2>().norm();
    AddRimFaceContact(query, HoleFace::kWall, q, hole.radius - rho, Inward(q, rho), rim.name, out);
  }
}

void AddRimChamferContacts(const Query& query, const Rim& rim, std::vector<ContactPoint>* out) {
  const HoleModel& hole = query.hole;
  const double r = query.peg.radius;
  const double sa = hole.sin_alpha, ca = hole.cos_alpha;
  const double zc = r * query.peg.u.z(), zs = r * query.peg.v.z();
  const double z_spread = Hypot(zc, zs);
  const double rho_c = rim.centre.head<2>().norm();
  const double rho_lo = std::max(rho_c - r, 0.0), rho_hi = rho_c + r;
  const double z_lo = rim.centre.z() - z_spread, z_hi = rim.centre.z() + z_spread;
  // Lower bound of the gap over the rim, and the range of the foot along the face.
  if (ca * (z_lo + hole.drop) - sa * (rho_hi - hole.radius) >= query.margin) return;
  const double along_lo = (rho_lo - hole.radius) * ca + (z_lo + hole.drop) * sa;
  const double along_hi = (rho_hi - hole.radius) * ca + (z_hi + hole.drop) * sa;
  if (along_hi < -kBoundaryTolerance || along_lo > hole.face_length + kBoundaryTolerance) return;

  const Trig2 t = RimRadiusSquared(query, rim);
  const double z0 = rim.centre.z();
  const auto gap_at = [&](double cs, double sn) {
    const double c2 = cs * cs - sn * sn, s2 = 2 * sn * cs;
    const double p = t.p0 + t.a1 * cs + t.b1 * sn + t.a2 * c2 + t.b2 * s2;
    const double p1 = -t.a1 * sn + t.b1 * cs - 2 * t.a2 * s2 + 2 * t.b2 * c2;
    const double p2 = -t.a1 * cs - t.b1 * sn - 4 * t.a2 * c2 - 4 * t.b2 * s2;
    const double rho = std::sqrt(std::max(p, std::numeric_limits<double>::min()));
    const double z = z0 + zc * cs + zs * sn;
    const double z1 = -zc * sn + zs * cs, z2 = -zc * cs - zs * sn;
    Sample s;
    s.gap = ca * (z + hole.drop) - sa * (rho - hole.radius);
    s.d1 = ca * z1 - sa * p1 / (2 * rho);
    s.d2 = ca * z2 - sa * (p2 / (2 * rho) - p1 * p1 / (4 * rho * rho * rho));
    return s;
  };
  Angles angles;
  if (!FindMinimaSampled(gap_at, &angles)) angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};
  for (double psi : angles) {
    const Vector3d q = RimPoint(query, rim, psi);
    const double rho = q.head<2>().norm();
    const double gap = ca * (q.z() + hole.drop) - sa * (rho - hole.radius);
    const Vector3d in = Inward(q, rho);
    AddRimFaceContact(query, HoleFace::kChamfer, q, gap, Vector3d(sa * in.x(), sa * in.y(), ca),
                      rim.name, out);
  }
}

// ---- Hole edges against the peg --------------------------------------------------------

enum class PegPiece { kSide, kBottomFace, kTopFace, kBottomRim, kTopRim };

// Where an edge point e sits relative to the peg: axial coordinate h from the bottom face,
// radial offset `perp` from the axis (length rho_a).
struct PegLocal {
  double h = 0;
  Vector3d perp = Vector3d::Zero();
  double rho_a = 0;
};

PegLocal Localize(const PegModel& peg, const Vector3d& e) {
  PegLocal l;
  const Vector3d v = e - peg.c;
  l.h = peg.a.dot(v);
  l.perp = v - l.h * peg.a;
  l.rho_a = l.perp.norm();
  return l;
}

// Outward radial unit vector of the peg at an edge point (any one if it is on the axis).
// Projected once more onto the plane across the axis: when the point is within rounding of
// the axis, `perp` is rounding noise in every direction, and only its part across the axis
// keeps the witness on the side.
Vector3d Radial(const PegModel& peg, const PegLocal& l) {
  const Vector3d across = l.perp - peg.a.dot(l.perp) * peg.a;
  const double norm = across.norm();
  return norm > 0 ? Vector3d(across / norm) : peg.u;
}

bool IsInsidePeg(const PegModel& peg, const PegLocal& l) {
  return l.h > 0 && l.h < peg.length && l.rho_a < peg.radius;
}

// Whether the piece's gap at an edge point e outside the peg is the distance from e to the
// solid peg: e lies in that piece's region. Inside the peg only the rims count here (the
// sides and faces are sorted out in TryEdgeCandidate): an edge inside the peg near a rim is
// the edge-against-rim contact gone past zero, the closest approach of the two circles with
// a negative gap, so that the contact does not vanish (nor the peg fall through the edge) the
// moment the two circles cross.
bool OnPegPiece(const PegModel& peg, PegPiece piece, const PegLocal& l) {
  constexpr double tol = kBoundaryTolerance;
  const double r = peg.radius, L = peg.length;
  if (IsInsidePeg(peg, l)) return piece == PegPiece::kBottomRim || piece == PegPiece::kTopRim;
  switch (piece) {
    case PegPiece::kSide: return l.h >= -tol && l.h <= L + tol && l.rho_a >= r - tol;
    case PegPiece::kBottomFace: return l.h <= tol && l.rho_a <= r + tol;
    case PegPiece::kTopFace: return l.h >= L - tol && l.rho_a <= r + tol;
    // No slack on the rims' regions: a minimum of the distance to a rim circle found just
    // across the boundary is not a minimum of the distance to the solid (the side or face
    // beyond is nearer), and a true minimum on the boundary is the side's or the face's as
    // well. But an edge point on the rim itself (to the slack) touches it, whichever side of
    // the boundary rounding puts it: the moment the circles cross, a time-stepper's gap of 0.
    case PegPiece::kBottomRim: return (l.h <= 0 && l.rho_a >= r) || Hypot(l.rho_a - r, l.h) <= tol;
    case PegPiece::kTopRim: return (l.h >= L && l.rho_a >= r) || Hypot(l.rho_a - r, l.h - L) <= tol;
  }
  return false;
}

struct EdgeCircle {
  double radius;
  double z;
  const char* name;
};

Vector3d EdgePoint(const EdgeCircle& edge, double beta) {
  return Vector3d(edge.radius * std::cos(beta), edge.radius * std::sin(beta), edge.z);
}

struct EdgeCandidate {
  double beta;
  PegPiece piece;
  ContactPoint contact;
};

// The contact of piece `piece` with the edge point e(beta), if it is one.
void TryEdgeCandidate(const Query& query, const EdgeCircle& edge, PegPiece piece, double beta,
                      std::vector<EdgeCandidate>* out) {
  const PegModel& peg = query.peg;
  const Vector3d e = EdgePoint(edge, beta);
  const PegLocal l = Localize(peg, e);
  if (IsInsidePeg(peg, l) && piece != PegPiece::kBottomRim && piece != PegPiece::kTopRim) {
    // Inside the peg: out through this piece if it is the nearest way (within rounding), else
    // through the nearest one. The peg is convex, so every point inside it is a penetration
    // and its nearest way out is exact (unlike a point inside the hole part, whose candidate
    // may come from a face far off: AddRimFaceContact). An edge cutting through the peg's
    // corner at a shallow angle has no minimum of any one piece inside that piece's region:
    // it is reported this way, from the candidates of the others.
    const double side = peg.radius - l.rho_a, bottom = l.h, top = peg.length - l.h;
    const double depth = std::min({side, bottom, top});
    const double own = piece == PegPiece::kSide         ? side
                       : piece == PegPiece::kBottomFace ? bottom
                                                        : top;
    if (own > depth + kBoundaryTolerance) {
      piece = depth == side     ? PegPiece::kSide
              : depth == bottom ? PegPiece::kBottomFace
                                : PegPiece::kTopFace;
    }
  } else if (!OnPegPiece(peg, piece, l)) {
    return;
  }
  double gap = 0;
  Vector3d n;
  const char* name = kPegSide;
  switch (piece) {
    case PegPiece::kSide:
      gap = l.rho_a - peg.radius;
      n = -Radial(peg, l);  // the side's inward normal
      break;
    case PegPiece::kBottomFace:
      gap = -l.h;
      n = peg.a;
      name = kPegFaceBottom;
      break;
    case PegPiece::kTopFace:
      gap = l.h - peg.length;
      n = -peg.a;
      name = kPegFaceTop;
      break;
    case PegPiece::kBottomRim:
    case PegPiece::kTopRim: {
      const bool bottom = piece == PegPiece::kBottomRim;
      name = bottom ? kPegRimBottom : kPegRimTop;
      const Vector3d radial = Radial(peg, l);
      const double axial = bottom ? 0.0 : peg.length;
      // Witness minus edge point, from the parts that are each exact: (r - rho_a) and
      // (axial - h) are small differences of nearby numbers, never of large coordinates.
      const Vector3d d = (peg.radius - l.rho_a) * radial + (axial - l.h) * peg.a;
      gap = IsInsidePeg(peg, l) ? -d.norm() : d.norm();
      if (gap != 0) {
        n = d / gap;  // inside: from the rim toward the edge point, the way the rim must go
      } else {
        // The two circles touch: the normal is their common perpendicular, oriented into
        // the peg (opposite the rim's outward directions).
        const Vector3d t_edge(-std::sin(beta), std::cos(beta), 0);
        const Vector3d t_rim = peg.a.cross(radial);
        const Vector3d away = radial + (bottom ? -peg.a : peg.a);
        n = t_edge.cross(t_rim);
        if (n.norm() < 1e-12) n = away;
        n.normalize();
        if (n.dot(away) > 0) n = -n;
      }
      break;
    }
  }
  if (!(gap < query.margin)) return;
  EdgeCandidate candidate;
  candidate.beta = beta;
  candidate.piece = piece;
  candidate.contact = MakeContact(e, n, gap, name, edge.name, true);
  out->push_back(std::move(candidate));
}

// rho_a(beta)^2, the squared distance of the edge point e(beta) from the peg axis, as a
// degree-2 trigonometric polynomial; p0 its constant term. With c' = c - (0, 0, z_e), k0 = a.c'
// and c_perp = c' - k0 a: v = e - c = Re (cos, sin, 0) - c', rho_a^2 = |v|^2 - (a.v)^2, and
// (a_x cos + a_y sin)^2 = (a_x^2 + a_y^2) / 2 + (a_x^2 - a_y^2) / 2 cos 2beta + a_x a_y sin 2beta.
Trig2 EdgeAxisDistanceSquared(const PegModel& peg, const EdgeCircle& edge) {
  const double Re = edge.radius;
  const Vector3d c = peg.c - Vector3d(0, 0, edge.z);
  const Vector3d cp = c - peg.a.dot(c) * peg.a;  // bottom centre off the edge plane's axis
  const double ax = peg.a.x(), ay = peg.a.y();
  Trig2 t;
  t.p0 = Re * Re * (1 - (ax * ax + ay * ay) / 2) + cp.squaredNorm();
  t.a1 = -2 * Re * cp.x();
  t.b1 = -2 * Re * cp.y();
  t.a2 = -Re * Re * (ax * ax - ay * ay) / 2;
  t.b2 = -Re * Re * ax * ay;
  return t;
}

void AddEdgeContacts(const Query& query, const EdgeCircle& edge, std::vector<ContactPoint>* out) {
  const PegModel& peg = query.peg;
  const double r = peg.radius, L = peg.length, Re = edge.radius;
  // Distance from the edge circle to a point p.
  const auto circle_distance = [&](const Vector3d& p) {
    return Hypot(p.head<2>().norm() - Re, p.z() - edge.z);
  };
  const Vector3d middle = peg.c + 0.5 * L * peg.a;
  if (circle_distance(middle) - Hypot(r, 0.5 * L) >= query.margin) return;

  std::vector<EdgeCandidate> found;
  // Axial coordinate of the edge point: h(beta) = Re (ax cos + ay sin) - k0.
  const double k0 = peg.a.dot(peg.c - Vector3d(0, 0, edge.z));
  const double h_spread = Re * Hypot(peg.a.x(), peg.a.y());
  const double beta_up = std::atan2(peg.a.y(), peg.a.x());  // largest h
  const Trig2 s = EdgeAxisDistanceSquared(peg, edge);
  const double inf = std::numeric_limits<double>::infinity();
  // The arc of the edge under (or over) a level face: rho_a^2 = p0 + m cos(beta - c) <= r^2.
  const auto face_arc = [&] {
    const double m = Hypot(s.a1, s.b1);
    const double excess = s.p0 - r * r;
    return SpreadOverArc(std::atan2(s.b1, s.a1) + kPi,
                         m > 0 ? excess / m : (excess > 0 ? inf : -inf));
  };

  // Side: minima of rho_a^2, where the edge point's axial coordinate can be on the side.
  if (h_spread - k0 >= -kBoundaryTolerance && -h_spread - k0 <= L + kBoundaryTolerance &&
      std::sqrt(std::max(s.p0 - s.Spread(), 0.0)) - r < query.margin) {
    Angles angles;
    if (s.Spread() <= kFlatTolerance * std::sqrt(s.p0)) {
      angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};  // centred, level: a ring around the side
    } else {
      angles = FindTrig2Extrema(s.a1, s.b1, s.a2, s.b2, /*want_max=*/false);
    }
    for (double beta : angles) TryEdgeCandidate(query, edge, PegPiece::kSide, beta, &found);
  }
  // Faces: the edge point highest along the axis (bottom face) or lowest (top face).
  const bool level = h_spread <= kFlatTolerance;
  if (k0 - h_spread < query.margin) {
    const Angles angles = level ? face_arc() : Angles{beta_up};
    for (double beta : angles) TryEdgeCandidate(query, edge, PegPiece::kBottomFace, beta, &found);
  }
  if (-h_spread - k0 - L < query.margin) {
    const Angles angles = level ? face_arc() : Angles{beta_up + kPi};
    for (double beta : angles) TryEdgeCandidate(query, edge, PegPiece::kTopFace, beta, &found);
  }
  // Rims: minima of the squared distance D(beta) from the edge point to the rim circle,
  // D = |v|^2 - 2 r rho_a + r^2 with v = e - centre.
  for (const PegPiece piece : {PegPiece::kBottomRim, PegPiece::kTopRim}) {
    const Vector3d centre = piece == PegPiece::kBottomRim ? peg.c : Vector3d(peg.c + L * peg.a);
    // Lower bounds of the distance between the circles: from the rim's centre, and from the
    // ranges of height and of distance from the hole axis over the rim.
    if (circle_distance(centre) - r >= query.margin) continue;
    const double z_spread = r * Hypot(peg.a.x(), peg.a.y());
    if (std::abs(centre.z() - edge.z) - z_spread >= query.margin) continue;
    const double rho_c = centre.head<2>().norm();
    if (std::max(Re - rho_c - r, rho_c - r - Re) >= query.margin) continue;
    const Vector3d cc = centre - Vector3d(0, 0, edge.z);
    const double kc = peg.a.dot(cc);
    const auto distance_at = [&](double cs, double sn) {
      const double w = cc.x() * cs + cc.y() * sn;
      const double vv = Re * Re + cc.squaredNorm() - 2 * Re * w;
      const double vv1 = 2 * Re * (cc.x() * sn - cc.y() * cs), vv2 = 2 * Re * w;
      const double h = Re * (peg.a.x() * cs + peg.a.y() * sn) - kc;
      const double h1 = Re * (-peg.a.x() * sn + peg.a.y() * cs), h2 = -(h + kc);
      const double ss = std::max(vv - h * h, std::numeric_limits<double>::min());
      const double ss1 = vv1 - 2 * h * h1, ss2 = vv2 - 2 * (h1 * h1 + h * h2);
      const double rho_a = std::sqrt(ss);
      Sample sample;
      // The gap from its exact parts (D itself cancels to 1e-20 m^2 near contact).
      sample.gap = Hypot(rho_a - r, h);
      sample.d1 = vv1 - r * ss1 / rho_a;
      sample.d2 = vv2 - r * (ss2 / rho_a - ss1 * ss1 / (2 * ss * rho_a));
      return sample;
    };
    Angles angles;
    if (!FindMinimaSampled(distance_at, &angles)) angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};
    for (double beta : angles) TryEdgeCandidate(query, edge, piece, beta, &found);
  }

  // One contact found from both sides of a boundary between pieces is kept once.
  for (std::size_t i = 0; i < found.size(); ++i) {
    bool duplicate = false;
    for (std::size_t j = 0; j < i && !duplicate; ++j) {
      duplicate = std::abs(std::remainder(found[i].beta - found[j].beta, kTwoPi)) < kSameAngle &&
                  std::abs(found[i].contact.gap - found[j].contact.gap) <= kBoundaryTolerance;
    }
    if (!duplicate) out->push_back(std::move(found[i].contact));
  }
}

HoleModel MakeHoleModel(const geometry::Hole& hole) {
  HoleModel m;
  m.radius = hole.radius;
  m.depth = hole.depth;
  m.chamfered = hole.chamfer > 0;
  if (m.chamfered) {
    m.chamfer = hole.chamfer;
    m.sin_alpha = std::sin(hole.chamfer_angle);
    m.cos_alpha = std::cos(hole.chamfer_angle);
    m.drop = hole.chamfer * std::tan(hole.chamfer_angle);
    m.face_length = hole.chamfer / m.cos_alpha;
  }
  m.top_radius = hole.radius + m.chamfer;
  return m;
}

void CheckParts(const geometry::Peg& peg, const geometry::Hole& hole) {
  if (peg.shape != geometry::PegShape::kCylinder || hole.shape != geometry::HoleShape::kRound) {
    throw std::invalid_argument(
        "FindRoundHoleContacts: needs a cylinder peg and a round hole, got a " +
        std::string(geometry::ToString(peg.shape)) + " peg and a " +
        std::string(geometry::ToString(hole.shape)) + " hole");
  }
  if (!(peg.radius > 0 && peg.length > 0 && std::isfinite(peg.radius) &&
        std::isfinite(peg.length))) {
    throw std::invalid_argument("FindRoundHoleContacts: peg radius and length must be > 0");
  }
  if (!(hole.radius > 0 && hole.depth > 0 && std::isfinite(hole.radius) &&
        std::isfinite(hole.depth))) {
    throw std::invalid_argument("FindRoundHoleContacts: hole radius and depth must be > 0");
  }
  if (!(hole.chamfer >= 0 && std::isfinite(hole.chamfer))) {
    throw std::invalid_argument("FindRoundHoleContacts: hole chamfer must be >= 0");
  }
  if (hole.chamfer > 0) {
    if (!(hole.chamfer_angle > 0 && hole.chamfer_angle < kPi / 2)) {
      throw std::invalid_argument("FindRoundHoleContacts: chamfer angle must be in (0, pi/2)");
    }
    if (!(hole.chamfer * std::tan(hole.chamfer_angle) < hole.depth)) {
      throw std::invalid_argument("FindRoundHoleContacts: the chamfer is as deep as the hole");
    }
  }
}

}  // namespace

std::vector<ContactPoint> FindRoundHoleContacts(const geometry::Peg& peg,
                                                const geometry::Hole& hole,
                                                const Eigen::Isometry3d& X_HP, double margin) {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  FM_DEMAND(std::isfinite(margin) && margin >= 0, "margin must be >= 0 and finite");
  CheckParts(peg, hole);

  Query query;
  query.hole = MakeHoleModel(hole);
  query.margin = margin;
  query.peg.radius = peg.radius;
  query.peg.length = peg.length;
  query.peg.c = X_HP.translation();
  query.peg.u = X_HP.linear().col(0);
  query.peg.v = X_HP.linear().col(1);
  query.peg.a = X_HP.linear().col(2);

  std::vector<ContactPoint> contacts;
  // The hole part lies in z <= 0: a peg whose lowest point is a margin above has no contact.
  const PegModel& p = query.peg;
  const double lowest =
      std::min(p.c.z(), p.c.z() + p.length * p.a.z()) - p.radius * Hypot(p.a.x(), p.a.y());
  if (lowest >= margin) return contacts;
  contacts.reserve(8);  // a three-point state with a ring or two fits without reallocation

  const Rim rims[] = {{p.c, kPegRimBottom}, {p.c + p.length * p.a, kPegRimTop}};
  for (const Rim& rim : rims) {
    AddRimPlaneContacts(query, rim, HoleFace::kTop, &contacts);
    AddRimPlaneContacts(query, rim, HoleFace::kBottom, &contacts);
    AddRimWallContacts(query, rim, &contacts);
    if (query.hole.chamfered) AddRimChamferContacts(query, rim, &contacts);
  }
  AddEdgeContacts(query, {query.hole.radius, -query.hole.drop, kHoleEdgeMouth}, &contacts);
  if (query.hole.chamfered) {
    AddEdgeContacts(query, {query.hole.top_radius, 0.0, kHoleEdgeChamfer}, &contacts);
  }
  // One contact found twice (two candidates of one feature pair that meet at one point,
  // such as a rim point that is both the lowest and the outermost, pushed out the same way).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const ContactPoint& c = contacts[i];
    const bool duplicate =
        std::any_of(contacts.begin(), contacts.begin() + kept, [&](const ContactPoint& u) {
          return u.hole_feature == c.hole_feature && u.peg_feature == c.peg_feature &&
                 (u.p_HC - c.p_HC).norm() <= kBoundaryTolerance &&
                 std::abs(u.gap - c.gap) <= kBoundaryTolerance;
        });
    if (duplicate) continue;
    if (kept != i) contacts[kept] = std::move(contacts[i]);
    ++kept;
  }
  contacts.resize(kept);
  SortContacts(contacts);
  return contacts;
}

}  // namespace finemotion::contact
