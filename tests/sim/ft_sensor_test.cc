// The wrist sensor model against closed forms: sample-and-hold at its rate, the first-order
// filter's step response y_k = x (1 − (1 − α)^k) with α = 1 − exp(−2π f_c T), the noise's
// mean and standard deviation, and the determinism of its random stream.

#include "sim/ft_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "tests/support/sample_scale.h"

namespace finemotion::sim {
namespace {

Vector6 Wrench(double f) {
  Vector6 w;
  w << f, 2 * f, -f, 0.1 * f, 0, -0.2 * f;
  return w;
}

TEST(ForceTorqueSensor, SamplesAtItsRateAndHoldsBetween) {
  ForceTorqueSensorOptions o;
  o.rate_hz = 100;  // every 10 ms
  o.cutoff_hz = std::numeric_limits<double>::infinity();
  o.bias = Wrench(0.5);
  ForceTorqueSensor sensor(o, 1);
  sensor.Reset(0, Vector6::Zero());
  EXPECT_EQ(sensor.output(), o.bias);
  // 4 ms later no sample is due: the output holds.
  EXPECT_EQ(sensor.Update(0.004, Wrench(3)), o.bias);
  // At 10 ms the sample of the true wrench plus the bias appears exactly.
  EXPECT_EQ(sensor.Update(0.010, Wrench(3)), Wrench(3) + o.bias);
  EXPECT_EQ(sensor.Update(0.015, Wrench(7)), Wrench(3) + o.bias);
}

TEST(ForceTorqueSensor, FilterFollowsTheFirstOrderStepResponse) {
  ForceTorqueSensorOptions o;
  o.rate_hz = 1000;
  o.cutoff_hz = 50;
  ForceTorqueSensor sensor(o, 1);
  sensor.Reset(0, Vector6::Zero());
  const double T = 1 / o.rate_hz;
  const double alpha = 1 - std::exp(-2 * std::numbers::pi * o.cutoff_hz * T);
  for (int k = 1; k <= 40; ++k) {
    const Vector6& y = sensor.Update(k * T, Wrench(1));
    const double expected = 1 - std::pow(1 - alpha, k);
    EXPECT_NEAR(y(0), expected, 1e-12) << k;
    EXPECT_NEAR(y(1), 2 * expected, 1e-12) << k;
  }
  // The time constant: after 1 / (2π f_c) the step is 1 − 1/e of the way (to the
  // discretisation of one sample).
  o.cutoff_hz = 1 / (2 * std::numbers::pi * 0.01);  // τ = 10 ms, ten samples
  ForceTorqueSensor again(o, 1);
  again.Reset(0, Vector6::Zero());
  const double tau = 1 / (2 * std::numbers::pi * o.cutoff_hz);
  const int k_tau = static_cast<int>(std::lround(tau / T));
  const double y_tau = again.Update(k_tau * T, Wrench(1))(0);
  EXPECT_NEAR(y_tau, 1 - std::exp(-k_tau * T / tau), 1e-12);
  EXPECT_NEAR(y_tau, 1 - 1 / std::numbers::e, 1e-12);
}

TEST(ForceTorqueSensor, NoiseHasItsMeanAndStandardDeviation) {
  ForceTorqueSensorOptions o;
  o.cutoff_hz = std::numeric_limits<double>::infinity();
  o.bias = Wrench(0.1);
  o.noise_stddev << 0.05, 0.05, 0.2, 0.001, 0.001, 0.002;
  ForceTorqueSensor sensor(o, 7);
  sensor.Reset(0, Vector6::Zero());
  const int n = test_support::Samples(40000);
  Vector6 sum = Vector6::Zero(), sum2 = Vector6::Zero();
  for (int k = 1; k <= n; ++k) {
    const Vector6 y = sensor.Update(k / o.rate_hz, Vector6::Zero()) - o.bias;
    sum += y;
    sum2 += y.cwiseProduct(y);
  }
  for (int i = 0; i < 6; ++i) {
    const double mean = sum(i) / n;
    const double sd = std::sqrt(sum2(i) / n - mean * mean);
    // 5 standard errors: a failure is a broken noise model, not bad luck.
    EXPECT_NEAR(mean, 0, 5 * o.noise_stddev(i) / std::sqrt(n)) << i;
    EXPECT_NEAR(sd, o.noise_stddev(i), 5 * o.noise_stddev(i) / std::sqrt(2.0 * n)) << i;
  }
}

TEST(ForceTorqueSensor, OneSeedOneStream) {
  ForceTorqueSensorOptions o;
  o.noise_stddev = Vector6::Constant(0.1);
  auto run = [&](std::uint64_t seed) {
    ForceTorqueSensor sensor(o, seed);
    sensor.Reset(0, Vector6::Zero());
    std::vector<Vector6> out;
    for (int k = 1; k <= 100; ++k) out.push_back(sensor.Update(k * 1e-3, Wrench(k)));
    return out;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(ForceTorqueSensor, RejectsInvalidOptions) {
  ForceTorqueSensorOptions o;
  o.rate_hz = 0;
  EXPECT_THROW(ForceTorqueSensor(o, 1), std::invalid_argument);
  o = ForceTorqueSensorOptions();
  o.cutoff_hz = -1;
  EXPECT_THROW(ForceTorqueSensor(o, 1), std::invalid_argument);
  o = ForceTorqueSensorOptions();
  o.noise_stddev(2) = -0.1;
  EXPECT_THROW(ForceTorqueSensor(o, 1), std::invalid_argument);
  o = ForceTorqueSensorOptions();
  o.bias(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ForceTorqueSensor(o, 1), std::invalid_argument);
}

}  // namespace
}  // namespace finemotion::sim
