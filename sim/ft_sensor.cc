#include "sim/ft_sensor.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace finemotion::sim {

std::string ForceTorqueSensorOptions::Check() const {
  if (!(rate_hz > 0 && std::isfinite(rate_hz))) return "sensor rate_hz must be positive";
  if (!(cutoff_hz > 0)) return "sensor cutoff_hz must be positive (+inf: no filter)";
  if (!bias.allFinite()) return "sensor bias must be finite";
  if (!noise_stddev.allFinite() || (noise_stddev.array() < 0).any()) {
    return "sensor noise_stddev must be finite and non-negative";
  }
  return {};
}

ForceTorqueSensor::ForceTorqueSensor(const ForceTorqueSensorOptions& options, std::uint64_t seed)
    : options_(options), rng_(seed) {
  const std::string why = options_.Check();
  if (!why.empty()) throw std::invalid_argument(why);
  period_ = 1 / options_.rate_hz;
  // The exact discretisation of a first-order low pass sampled every period:
  // y += (1 − exp(−2π f_c T)) (x − y).
  alpha_ = std::isinf(options_.cutoff_hz)
               ? 1.0
               : 1 - std::exp(-2 * std::numbers::pi * options_.cutoff_hz * period_);
}

void ForceTorqueSensor::Reset(double t, const Vector6& wrench) {
  output_ = wrench + options_.bias;
  next_sample_ = t + period_;
}

const Vector6& ForceTorqueSensor::Update(double t, const Vector6& true_wrench) {
  // A sample is due when t reaches it; the small slack keeps a sample at t = k T from being
  // missed by the rounding of a sum of steps.
  constexpr double kSampleSlack = 1e-12;  // s, far below any sample period
  while (next_sample_ <= t + kSampleSlack) {
    Vector6 sample = true_wrench + options_.bias;
    for (int i = 0; i < 6; ++i) {
      if (options_.noise_stddev(i) > 0) sample(i) += options_.noise_stddev(i) * normal_(rng_);
    }
    output_ += alpha_ * (sample - output_);
    next_sample_ += period_;
  }
  return output_;
}

}  // namespace finemotion::sim
