#pragma once
// The statistics a campaign reports, each with a fixed definition so that two programs (or
// two shard merges) compute the same bytes.

#include <vector>

namespace finemotion::verify {

// z for a two-sided 95 % interval: the 0.975 quantile of the standard normal.
inline constexpr double kZ95 = 1.959963984540054;

struct Interval {
  double low = 0;
  double high = 0;
};

// Wilson's score interval for a binomial proportion (Wilson 1927): the p for which the
// observed k successes in n trials lie within z standard errors,
//   (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n).
// Unlike the normal ("Wald") interval it stays inside [0, 1] and is not empty at k = 0 or
// k = n, which is where a verifier's figures live. Demands 0 <= successes <= trials, trials
// > 0.
Interval WilsonInterval(long successes, long trials, double z = kZ95);

// Order statistics of a sample: the median and the 95th percentile by linear interpolation
// between order statistics (Hyndman & Fan's type 7, numpy's and R's default), and the
// maximum. count = 0 gives zeros.
struct Distribution {
  long count = 0;
  double median = 0;
  double p95 = 0;
  double max = 0;
};
Distribution Summarise(std::vector<double> values);

// The type-7 quantile q in [0, 1] of a sorted, non-empty sample.
double SortedQuantile(const std::vector<double>& sorted, double q);

}  // namespace finemotion::verify
