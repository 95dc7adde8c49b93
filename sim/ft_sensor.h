#pragma once
// A wrist force/torque sensor: samples the true wrench at its own rate, adds a constant bias
// and white Gaussian noise per sample, and low-passes the samples with a first-order filter;
// between samples the output holds. The controller sees only this output.
//
// The noise comes from the sensor's own random stream (seeded): the same seed and the same
// true wrenches give bit-identical readings.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>

namespace finemotion::sim {

using Vector6 = Eigen::Matrix<double, 6, 1>;

struct ForceTorqueSensorOptions {
  double rate_hz = 1000;  // samples per second, > 0
  // Cut-off of the first-order low pass (Hz); +inf: no filter. A 1 kHz sensor with a 200 Hz
  // filter is a common setting of industrial wrist sensors.
  double cutoff_hz = 200;
  Vector6 bias = Vector6::Zero();          // N, N m, added to every sample
  Vector6 noise_stddev = Vector6::Zero();  // N, N m, per sample and component
  // Empty when valid; else the first rule broken.
  std::string Check() const;
};

class ForceTorqueSensor {
 public:
  // Throws std::invalid_argument for invalid options.
  ForceTorqueSensor(const ForceTorqueSensorOptions& options, std::uint64_t seed);

  // Restarts at time t with the filter settled on `wrench` (no start-up transient).
  void Reset(double t, const Vector6& wrench);
  // The true wrench over [t_prev, t]: takes every sample due by t and returns the output.
  const Vector6& Update(double t, const Vector6& true_wrench);
  const Vector6& output() const { return output_; }

 private:
  ForceTorqueSensorOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double period_ = 0;
  double alpha_ = 1;  // filter weight of a new sample
  double next_sample_ = 0;
  Vector6 output_ = Vector6::Zero();
};

}  // namespace finemotion::sim
