#include "verify/statistics.h"

#include <algorithm>
#include <cmath>

#include "geometry/demand.h"

namespace finemotion::verify {

Interval WilsonInterval(long successes, long trials, double z) {
  FM_DEMAND(trials > 0 && successes >= 0 && successes <= trials && z > 0,
            "WilsonInterval: demands 0 <= successes <= trials and trials > 0");
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = p + z2 / (2 * n);
  const double spread = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  const double scale = 1 + z2 / n;
  // At k = 0 and k = n one end is exactly 0 or 1 in real numbers; do not let rounding move it.
  Interval interval{(centre - spread) / scale, (centre + spread) / scale};
  if (successes == 0) interval.low = 0;
  if (successes == trials) interval.high = 1;
  return interval;
}

double SortedQuantile(const std::vector<double>& sorted, double q) {
  FM_DEMAND(!sorted.empty() && q >= 0 && q <= 1, "SortedQuantile: a non-empty sample, q in [0, 1]");
  const double h = (static_cast<double>(sorted.size()) - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Distribution Summarise(std::vector<double> values) {
  Distribution d;
  d.count = static_cast<long>(values.size());
  if (values.empty()) return d;
  std::sort(values.begin(), values.end());
  d.median = SortedQuantile(values, 0.5);
  d.p95 = SortedQuantile(values, 0.95);
  d.max = values.back();
  return d;
}

}  // namespace finemotion::verify
