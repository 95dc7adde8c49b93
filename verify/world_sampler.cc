#include "verify/world_sampler.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "verify/random_stream.h"

namespace finemotion::verify {

bool ModelError::IsValid(std::string* why) const {
  if (!(mass >= 0 && mass < 1)) {
    if (why != nullptr) *why = "the mass error must be in [0, 1) (a fraction of the mass)";
    return false;
  }
  if (!(com >= 0 && std::isfinite(com))) {
    if (why != nullptr) *why = "the centre-of-mass error must be finite and >= 0 (m)";
    return false;
  }
  return true;
}

SampledWorld SampleWorld(const io::Task& task, std::uint64_t seed, std::uint64_t trial,
                         const ModelError& model_error) {
  // The draws come in a fixed order, whatever the task: adding a field to the end keeps every
  // earlier draw of every trial where it was.
  TrialStream rng(seed, trial);
  constexpr double kTwoPi = 2 * std::numbers::pi;
  const double delta = task.uncertainty.position, theta_u = task.uncertainty.orientation;
  SampledWorld w;
  w.trial = trial;
  const double u_offset = rng.Uniform(), u_offset_direction = rng.Uniform();
  const double u_tilt = rng.Uniform(), u_tilt_direction = rng.Uniform(), u_yaw = rng.Uniform();
  w.mu = rng.Uniform(task.friction.low, task.friction.high);
  w.sensor_seed = rng.NextBits();
  w.mass_scale = 1 + model_error.mass * (2 * rng.Uniform() - 1);
  // A uniform point in the ball (3D: a uniform direction, z = cos of the polar angle uniform,
  // and a radius whose cube is uniform) or in the disc of the plane (2D: the radius's square
  // uniform).
  const double cz = 2 * rng.Uniform() - 1, az = kTwoPi * rng.Uniform(), u_radius = rng.Uniform();
  if (task.dimension == 2) {
    const double radius = model_error.com * std::sqrt(u_radius);
    w.com_offset = radius * Eigen::Vector3d(std::cos(az), std::sin(az), 0);
  } else {
    const double radius = model_error.com * std::cbrt(u_radius);
    const double sz = std::sqrt(std::max(0.0, 1 - cz * cz));
    w.com_offset = radius * Eigen::Vector3d(sz * std::cos(az), sz * std::sin(az), cz);
  }

  if (task.dimension == 2) {
    w.offset = Eigen::Vector2d(delta * (2 * u_offset - 1), 0);
    w.tilt = theta_u * (2 * u_tilt - 1);
    w.X_NT.translation() = Eigen::Vector3d(w.offset.x(), 0, 0);
    w.X_NT.linear() = Eigen::AngleAxisd(w.tilt, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    w.offset_pose = {w.offset.x(), 0.0, w.tilt};
    return w;
  }
  const double r = delta * std::sqrt(u_offset), a = kTwoPi * u_offset_direction;
  w.offset = Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
  w.tilt = theta_u * std::sqrt(u_tilt);
  w.tilt_direction = kTwoPi * u_tilt_direction;
  const bool box = task.peg.shape == geometry::PegShape::kBox;
  w.yaw = box ? theta_u * (2 * u_yaw - 1) : 0.0;
  // The hole's axis leans toward d = (cos ψ, sin ψ, 0): a turn by the tilt about z × d.
  const Eigen::Vector3d d(std::cos(w.tilt_direction), std::sin(w.tilt_direction), 0);
  w.X_NT.translation() = Eigen::Vector3d(w.offset.x(), w.offset.y(), 0);
  w.X_NT.linear() = (Eigen::AngleAxisd(w.tilt, Eigen::Vector3d::UnitZ().cross(d)) *
                     Eigen::AngleAxisd(w.yaw, Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
  // Z-Y-X angles in closed form (Eigen's eulerAngles puts the first angle in [0, π], which
  // turns a small negative yaw into a flip of all three).
  const Eigen::Matrix3d& R = w.X_NT.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  w.offset_pose = {w.offset.x(), w.offset.y(), 0.0, roll, pitch, yaw};
  return w;
}

sim::RolloutOptions RolloutOptionsFor(const SampledWorld& world) {
  sim::RolloutOptions options;
  options.X_NT = world.X_NT;
  options.seed = world.sensor_seed;
  options.mu = world.mu;
  options.estimate_mass_scale = world.mass_scale;
  options.estimate_com_offset = world.com_offset;
  return options;
}

}  // namespace finemotion::verify
