#pragma once
// One sampled world of a campaign: where the true hole (or plate) is relative to the nominal
// one, the friction of this world, the sensor's noise stream and the controller's error in
// its model of the peg. Drawn from the task's uncertainty by the trial's counter-based
// stream (verify/random_stream.h), so a world depends on (seed, trial) only.
//
// The distributions (docs/verify.md):
// - lateral offset: uniform in [−δ, δ] (2D); uniform over the disc of radius δ (3D: the
//   task's bound is on the length of (dx, dy));
// - orientation: the hole turned by a uniform angle in [−θ_u, θ_u] about z (2D); in 3D
//   tilted toward a uniform direction by θ_u √U (uniform over the small cap of half-angle
//   θ_u), and for a box also turned about its axis by a uniform yaw in [−θ_u, θ_u];
// - friction: uniform over the task's range;
// - the controller's model of the peg: mass scaled by a uniform factor in [1 − e_m, 1 + e_m]
//   and the centre of mass moved uniformly within a ball of radius e_c.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "io/task.h"
#include "sim/rollout.h"

namespace finemotion::verify {

// The controller's model error, drawn per trial (the plant keeps the true peg).
struct ModelError {
  double mass = 0.05;   // relative half-range of the mass estimate (5 %)
  double com = 0.0005;  // m, radius of the centre-of-mass error (0.5 mm)
  bool IsValid(std::string* why) const;
};

struct SampledWorld {
  std::uint64_t trial = 0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // m: (dx, 0) in 2D, (dx, dy) in 3D
  double tilt = 0;            // rad: 2D the turn about z (signed); 3D the tilt (≥ 0)
  double tilt_direction = 0;  // rad: 3D, the azimuth the hole's axis leans toward
  double yaw = 0;             // rad: 3D box, the turn about the hole's axis
  double mu = 0;
  std::uint64_t sensor_seed = 0;
  double mass_scale = 1;
  Eigen::Vector3d com_offset = Eigen::Vector3d::Zero();    // m, in the peg frame
  Eigen::Isometry3d X_NT = Eigen::Isometry3d::Identity();  // the true hole in the nominal one
  // X_NT as `finemotion simulate --offset` takes it (SI): (dx, dy, θ) in 2D, (dx, dy, dz,
  // roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) in 3D.
  std::vector<double> offset_pose;
};

SampledWorld SampleWorld(const io::Task& task, std::uint64_t seed, std::uint64_t trial,
                         const ModelError& model_error);

// The rollout options of that world (free-object plant, no trace).
sim::RolloutOptions RolloutOptionsFor(const SampledWorld& world);

}  // namespace finemotion::verify
