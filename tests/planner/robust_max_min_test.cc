// The semi-infinite max–min solver against problems whose robust optimum is known in closed
// form, and the properties its certificate promises (no dense sample below the margin, the
// robust design at least as good in the worst case as any other design tried).

#include "planner/robust_max_min.h"

#include <gtest/gtest.h>

#include <cmath>

namespace finemotion::planner {
namespace {

SearchBox Box(std::initializer_list<double> lower, std::initializer_list<double> upper) {
  SearchBox box;
  box.lower = Eigen::Map<const Eigen::VectorXd>(lower.begin(), static_cast<long>(lower.size()));
  box.upper = Eigen::Map<const Eigen::VectorXd>(upper.begin(), static_cast<long>(upper.size()));
  return box;
}

TEST(RobustMaxMin, CentreOfAnIntervalUnderQuadraticLoss) {
  // f = −(x − u)², u ∈ [a, b]: the worst case is the far end, so x* = (a + b)/2 and the
  // margin is −((b − a)/2)².
  const double a = 0.2, b = 0.9;
  const MarginFunction f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    return -(x(0) - u(0)) * (x(0) - u(0));
  };
  const RobustResult r =
      SolveRobustMaxMin(f, Box({-1}, {1}), Box({a}, {b}), Eigen::VectorXd::Constant(1, -0.8));
  EXPECT_NEAR(r.design(0), 0.5 * (a + b), 1e-6);
  EXPECT_NEAR(r.margin, -0.25 * (b - a) * (b - a), 1e-9);
  EXPECT_TRUE(r.converged);
  EXPECT_GE(r.recheck_min, r.margin);
}

TEST(RobustMaxMin, DistanceToTheNearestOfSeveralLinesIsTheIncentre) {
  // f = signed distance from x to the line through (cos u, sin u)·ρ with normal toward the
  // origin, u ∈ [0, 2π] on a circle of radius ρ: every direction is a constraint, so the
  // robust point is the centre and the margin is ρ (the largest circle inside all lines).
  const double rho = 0.3;
  const MarginFunction f = [rho](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    const Eigen::Vector2d n(std::cos(u(0)), std::sin(u(0)));
    return rho - n.dot(x.head<2>());
  };
  Eigen::VectorXd start(2);
  start << 0.5, -0.4;
  const RobustResult r = SolveRobustMaxMin(f, Box({-1, -1}, {1, 1}), Box({0}, {2 * M_PI}), start);
  EXPECT_LT(r.design.norm(), 1e-5);
  EXPECT_NEAR(r.margin, rho, 1e-5);
  EXPECT_LE(r.margin, rho + 1e-12);  // never claims more than the truth
}

TEST(RobustMaxMin, NoDenseSampleFallsBelowTheCertifiedMargin) {
  // A bumpy 2-D uncertainty (several local minima in u) and a 2-D design.
  const MarginFunction f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    return std::cos(3 * u(0)) * 0.2 + std::sin(5 * u(1)) * 0.1 - (x(0) - u(0)) * (x(0) - u(0)) -
           0.5 * (x(1) + u(1)) * (x(1) + u(1));
  };
  const SearchBox design = Box({-2, -2}, {2, 2}), uncertainty = Box({-1, -0.5}, {1, 0.5});
  const RobustResult r = SolveRobustMaxMin(f, design, uncertainty, Eigen::VectorXd::Zero(2));
  const WorstCase dense = DenseRecheck(f, r.design, uncertainty, 20000);
  EXPECT_GE(dense.value, r.margin - 1e-12);
  // A grid of other designs: none has a better worst case (checked on the same dense set).
  for (double x0 = -1; x0 <= 1.001; x0 += 0.25) {
    for (double x1 = -1; x1 <= 1.001; x1 += 0.25) {
      const Eigen::Vector2d x(x0, x1);
      EXPECT_LE(DenseRecheck(f, x, uncertainty, 2000).value, dense.value + 1e-6) << x.transpose();
    }
  }
}

TEST(RobustMaxMin, FixedSidesAreConstants) {
  // A zero-width side of either box is a constant: it never moves.
  const MarginFunction f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    return -std::abs(x(0) - u(0)) - std::abs(x(1) - u(1));
  };
  const RobustResult r = SolveRobustMaxMin(f, Box({0, 0.3}, {1, 0.3}), Box({0.4, 0.1}, {0.6, 0.1}),
                                           Eigen::Vector2d(0.9, 0.3));
  EXPECT_EQ(r.design(1), 0.3);
  EXPECT_NEAR(r.design(0), 0.5, 1e-5);
  EXPECT_NEAR(r.margin, -0.1 - 0.2, 1e-6);
}

TEST(RobustMaxMin, BadBoxesAreRejected) {
  const MarginFunction f = [](const Eigen::VectorXd&, const Eigen::VectorXd&) { return 0.0; };
  EXPECT_THROW(SolveRobustMaxMin(f, Box({1}, {0}), Box({0}, {1}), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
  EXPECT_THROW(SolveRobustMaxMin(f, Box({0}, {1}), Box({0}, {1}), Eigen::VectorXd::Constant(1, 2)),
               std::invalid_argument);
  EXPECT_THROW(SolveRobustMaxMin(f, Box({0}, {INFINITY}), Box({0}, {1}), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
}

TEST(RobustMaxMin, HaltonPointsAreTheRadicalInverses) {
  // Base 2: 1/2, 1/4, 3/4; base 3: 1/3, 2/3, 1/9.
  EXPECT_EQ(HaltonPoint(1, 2), Eigen::Vector2d(0.5, 1.0 / 3));
  EXPECT_EQ(HaltonPoint(2, 2), Eigen::Vector2d(0.25, 2.0 / 3));
  EXPECT_DOUBLE_EQ(HaltonPoint(3, 2)(0), 0.75);
  EXPECT_DOUBLE_EQ(HaltonPoint(3, 2)(1), 1.0 / 9);
}

}  // namespace
}  // namespace finemotion::planner
