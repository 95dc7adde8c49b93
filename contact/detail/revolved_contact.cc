// The shared pieces of the exact cylinder-peg contacts (see revolved_contact.h): moved here
// unchanged from cylinder_contact.cc so that the round hole and the disc plate run the same
// searches, with the peg and the margin passed explicitly instead of in a per-file Query.

#include "contact/detail/revolved_contact.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace finemotion::contact::detail {

using Eigen::Vector3d;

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

const SampleTable& SampleAngles() {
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

Trig2 RimRadiusSquared(const PegModel& peg, const Rim& rim) {
  const double r = peg.radius;
  const Eigen::Vector2d c = rim.centre.head<2>();
  const Eigen::Vector2d u = peg.u.head<2>(), v = peg.v.head<2>();
  Trig2 t;
  t.p0 = c.squaredNorm() + r * r * (u.squaredNorm() + v.squaredNorm()) / 2;
  t.a1 = 2 * r * c.dot(u);
  t.b1 = 2 * r * c.dot(v);
  t.a2 = r * r * (u.squaredNorm() - v.squaredNorm()) / 2;
  t.b2 = r * r * u.dot(v);
  return t;
}

namespace {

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

Vector3d EdgePoint(const EdgeCircle& edge, double beta) {
  return Vector3d(edge.radius * std::cos(beta), edge.radius * std::sin(beta), edge.z);
}

struct EdgeCandidate {
  double beta;
  PegPiece piece;
  ContactPoint contact;
};

// The contact of piece `piece` with the edge point e(beta), if it is one.
void TryEdgeCandidate(const PegModel& peg, double margin, const EdgeCircle& edge, PegPiece piece,
                      double beta, std::vector<EdgeCandidate>* out) {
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
  if (!(gap < margin)) return;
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

}  // namespace

void AddEdgeContacts(const PegModel& peg, double margin, const EdgeCircle& edge,
                     std::vector<ContactPoint>* out, bool split_maxima) {
  const double r = peg.radius, L = peg.length, Re = edge.radius;
  // Distance from the edge circle to a point p.
  const auto circle_distance = [&](const Vector3d& p) {
    return Hypot(p.head<2>().norm() - Re, p.z() - edge.z);
  };
  const Vector3d middle = peg.c + 0.5 * L * peg.a;
  if (circle_distance(middle) - Hypot(r, 0.5 * L) >= margin) return;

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
      std::sqrt(std::max(s.p0 - s.Spread(), 0.0)) - r < margin) {
    Angles angles;
    if (s.Spread() <= kFlatTolerance * std::sqrt(s.p0)) {
      angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};  // centred, level: a ring around the side
    } else {
      angles = FindTrig2Extrema(s.a1, s.b1, s.a2, s.b2, /*want_max=*/false);
    }
    for (double beta : angles) TryEdgeCandidate(peg, margin, edge, PegPiece::kSide, beta, &found);
  }
  // Faces: the edge point highest along the axis (bottom face) or lowest (top face).
  const bool level = h_spread <= kFlatTolerance;
  if (k0 - h_spread < margin) {
    const Angles angles = level ? face_arc() : Angles{beta_up};
    for (double beta : angles)
      TryEdgeCandidate(peg, margin, edge, PegPiece::kBottomFace, beta, &found);
  }
  if (-h_spread - k0 - L < margin) {
    const Angles angles = level ? face_arc() : Angles{beta_up + kPi};
    for (double beta : angles)
      TryEdgeCandidate(peg, margin, edge, PegPiece::kTopFace, beta, &found);
  }
  // Where the edge crosses the peg's cylinder, rho_a(beta) = r: one root at most between
  // consecutive extrema of rho_a^2, found by bisection (for the rims' search below).
  std::vector<double> crossings;
  if (split_maxima) {
    std::vector<double> ext;
    for (const bool want_max : {true, false}) {
      for (double x : FindTrig2Extrema(s.a1, s.b1, s.a2, s.b2, want_max)) ext.push_back(Wrap(x));
    }
    std::sort(ext.begin(), ext.end());
    const auto excess = [&](double t) {
      return s.p0 + s.a1 * std::cos(t) + s.b1 * std::sin(t) + s.a2 * std::cos(2 * t) +
             s.b2 * std::sin(2 * t) - r * r;
    };
    for (std::size_t i = 0; i < ext.size(); ++i) {
      double lo = ext[i], hi = i + 1 < ext.size() ? ext[i + 1] : ext[0] + kTwoPi;
      const bool lo_negative = excess(lo) < 0;
      if (lo_negative == (excess(hi) < 0)) continue;
      for (int it = 0; it < kMaxIterations && hi - lo > kAngleResolution * kTwoPi; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((excess(mid) < 0) == lo_negative ? lo : hi) = mid;
      }
      crossings.push_back(0.5 * (lo + hi));
    }
  }
  // Rims: minima of the squared distance D(beta) from the edge point to the rim circle,
  // D = |v|^2 - 2 r rho_a + r^2 with v = e - centre.
  for (const PegPiece piece : {PegPiece::kBottomRim, PegPiece::kTopRim}) {
    const Vector3d centre = piece == PegPiece::kBottomRim ? peg.c : Vector3d(peg.c + L * peg.a);
    // Lower bounds of the distance between the circles: from the rim's centre, and from the
    // ranges of height and of distance from the hole axis over the rim.
    if (circle_distance(centre) - r >= margin) continue;
    const double z_spread = r * Hypot(peg.a.x(), peg.a.y());
    if (std::abs(centre.z() - edge.z) - z_spread >= margin) continue;
    const double rho_c = centre.head<2>().norm();
    if (std::max(Re - rho_c - r, rho_c - r - Re) >= margin) continue;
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
    if (!FindMinimaSampled(distance_at, &angles, split_maxima)) {
      angles = {0, kTwoPi / 3, 2 * kTwoPi / 3};
    }
    for (double beta : angles) TryEdgeCandidate(peg, margin, edge, piece, beta, &found);
    if (split_maxima) {
      // Near the rim's plane (|h| small) the distance has a sharp minimum, |h| wide over
      // rho_a', next to each crossing of the edge with the peg's cylinder, which 16 samples
      // cannot resolve. Search each crossing's neighbourhood: step away from it against d1 until
      // d1 changes sign, then polish in that bracket.
      const auto derivs = [&](double t) {
        const Sample at = distance_at(std::cos(t), std::sin(t));
        return std::array<double, 2>{at.d1, at.d2};
      };
      for (double beta : crossings) {
        const double d0 = derivs(beta)[0];
        if (d0 == 0) {
          TryEdgeCandidate(peg, margin, edge, piece, beta, &found);
          continue;
        }
        const double dir = d0 > 0 ? -1.0 : 1.0;
        for (double step = 1e-12; step < kPi / 8; step *= 4) {
          const double t = beta + dir * step;
          if ((derivs(t)[0] > 0) == (d0 > 0)) continue;
          const double lo = std::min(beta, t), hi = std::max(beta, t);
          const double root = SolveBracketed(derivs, lo, hi, derivs(lo)[0] < 0);
          TryEdgeCandidate(peg, margin, edge, piece, root, &found);
          break;
        }
      }
    }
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

void RemoveDuplicateContacts(std::vector<ContactPoint>* out) {
  std::vector<ContactPoint>& contacts = *out;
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
}

}  // namespace finemotion::contact::detail
