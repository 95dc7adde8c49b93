// The campaign statistics against independent forms: Wilson's interval as the roots of its
// defining quadratic (n + z²) p² − (2k + z²) p + k²/n = 0, and the quantiles against values
// numpy.percentile gives (its default, linear, is type 7).

#include "verify/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace finemotion::verify {
namespace {

TEST(WilsonInterval, AreTheRootsOfTheScoreQuadratic) {
  for (const auto& [k, n] : {std::pair{0L, 10L}, std::pair{3L, 10L}, std::pair{10L, 10L},
                             std::pair{990L, 1000L}, std::pair{1L, 1L}, std::pair{57L, 200L}}) {
    // |p̂ − p| = z √(p (1 − p) / n), squared: a quadratic in p.
    const double z = kZ95, nn = static_cast<double>(n), kk = static_cast<double>(k);
    const double a = nn + z * z, b = -(2 * kk + z * z), c = kk * kk / nn;
    const double root = std::sqrt(b * b - 4 * a * c);
    const double low = (-b - root) / (2 * a), high = (-b + root) / (2 * a);
    const Interval w = WilsonInterval(k, n);
    EXPECT_NEAR(w.low, std::max(low, 0.0), 1e-12) << k << "/" << n;
    EXPECT_NEAR(w.high, std::min(high, 1.0), 1e-12) << k << "/" << n;
    EXPECT_LE(w.low, kk / nn);
    EXPECT_GE(w.high, kk / nn);
  }
}

TEST(WilsonInterval, EndsAtZeroAndOneExactlyAndIsSymmetric) {
  EXPECT_EQ(WilsonInterval(0, 25).low, 0);
  EXPECT_EQ(WilsonInterval(25, 25).high, 1);
  // All successes in n trials: the upper end of the failures' interval, n / (n + z²) below.
  EXPECT_NEAR(WilsonInterval(25, 25).low, 25 / (25 + kZ95 * kZ95), 1e-15);
  const Interval a = WilsonInterval(7, 30), b = WilsonInterval(23, 30);
  EXPECT_NEAR(a.low, 1 - b.high, 1e-15);
  EXPECT_NEAR(a.high, 1 - b.low, 1e-15);
}

TEST(Summarise, QuantilesAreNumpysLinearOnes) {
  // numpy.percentile(range(1, 11), [50, 95]) = [5.5, 9.55].
  const Distribution d = Summarise({10, 3, 1, 2, 9, 4, 8, 5, 7, 6});
  EXPECT_EQ(d.count, 10);
  EXPECT_DOUBLE_EQ(d.median, 5.5);
  EXPECT_NEAR(d.p95, 9.55, 1e-12);
  EXPECT_EQ(d.max, 10);
  const Distribution one = Summarise({2.5});
  EXPECT_EQ(one.median, 2.5);
  EXPECT_EQ(one.p95, 2.5);
  const Distribution none = Summarise({});
  EXPECT_EQ(none.count, 0);
  EXPECT_EQ(none.max, 0);
}

}  // namespace
}  // namespace finemotion::verify
