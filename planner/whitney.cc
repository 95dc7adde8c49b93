#include "planner/whitney.h"

#include <cmath>
#include <numbers>

#include "geometry/demand.h"

namespace finemotion::planner {
namespace {

// l tan(theta) + r (cos(theta) + sec(theta)) - 2R: increasing in theta on [0, pi/2), since
// its derivative l sec^2 + r sin (sec^2 - 1) is non-negative.
double TwoPointResidual(double r, double R, double depth, double theta) {
  return depth * std::tan(theta) + r * (std::cos(theta) + 1.0 / std::cos(theta)) - 2.0 * R;
}

TwoPointContact MakeContact(double r, double theta, double depth) {
  TwoPointContact contact;
  contact.tilt = theta;
  contact.depth = depth;
  // Bottom centre at depth l and K on the side: s cos(theta) = l + r sin(theta).
  contact.contact_length = (depth + r * std::sin(theta)) / std::cos(theta);
  // The touching corner (on the wall opposite K) is the bottom corner that the tilt raises:
  // it sits r sin(theta) above the bottom centre, i.e. at depth l - r sin(theta).
  contact.corner_depth = contact.contact_length * std::cos(theta) - 2.0 * r * std::sin(theta);
  contact.corner_in_hole = contact.corner_depth >= 0.0;
  return contact;
}

}  // namespace

TwoPointContact CalcTwoPointContactAtDepth(double r, double R, double depth) {
  FM_DEMAND(r > 0 && r < R && std::isfinite(R), "two-point contact needs 0 < r < R");
  FM_DEMAND(depth >= 0 && std::isfinite(depth), "two-point depth must be >= 0 and finite");
  // Bisection on a monotone residual: robust for every depth, and 200 halvings of
  // [0, pi/2) reach the resolution of a double long before they run out.
  double lo = 0.0;
  double hi = std::numbers::pi / 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (TwoPointResidual(r, R, depth, mid) < 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return MakeContact(r, 0.5 * (lo + hi), depth);
}

std::optional<TwoPointContact> CalcTwoPointContactAtTilt(double r, double R, double theta) {
  FM_DEMAND(r > 0 && r < R && std::isfinite(R), "two-point contact needs 0 < r < R");
  FM_DEMAND(theta >= 0 && theta < std::numbers::pi / 2, "tilt must be in [0, pi/2)");
  if (theta == 0.0) return std::nullopt;
  const double depth = (2.0 * R - r * (std::cos(theta) + 1.0 / std::cos(theta))) / std::tan(theta);
  // A negative depth (a tilt so large that the relation puts the bottom centre above the
  // mouth) is returned as computed: its corner_in_hole is false, it is no two-point contact.
  return MakeContact(r, theta, depth);
}

WedgingCheck CalcWedgingCheck(double r, double R, double mu) {
  FM_DEMAND(mu > 0 && std::isfinite(mu), "wedging needs mu > 0");
  FM_DEMAND(r > 0 && r < R, "wedging needs 0 < r < R");
  return WedgingCheck{.max_depth = mu * 2.0 * R, .onset_tilt = ((R - r) / R) / mu};
}

bool CanWedge(double depth, double R, double mu) { return depth / (2.0 * R) < mu; }

JammingDiagram CalcJammingDiagram(double r, double mu, double depth) {
  FM_DEMAND(mu > 0 && std::isfinite(mu), "the jamming diagram needs mu > 0");
  FM_DEMAND(r > 0 && depth >= 0 && std::isfinite(depth), "bad jamming-diagram geometry");
  JammingDiagram diagram;
  diagram.mu = mu;
  diagram.lambda = depth / (mu * 2.0 * r);
  const double lambda = diagram.lambda;
  diagram.vertices = {
      Eigen::Vector2d(1.0 / mu, -(2.0 * lambda + 1.0)), Eigen::Vector2d(1.0 / mu, -1.0),
      Eigen::Vector2d(-1.0 / mu, 2.0 * lambda + 1.0), Eigen::Vector2d(-1.0 / mu, 1.0)};
  return diagram;
}

bool IsJamFree(const JammingDiagram& diagram, double fx_over_fz, double m_over_r_fz) {
  const double mu = diagram.mu;
  return std::abs(fx_over_fz) < 1.0 / mu &&
         std::abs(m_over_r_fz + mu * (1.0 + diagram.lambda) * fx_over_fz) < diagram.lambda;
}

}  // namespace finemotion::planner
