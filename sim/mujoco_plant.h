#pragma once
// The free-object plant of the plan executor (control/plant.h) on MuJoCo 2.2.2 instead of the
// native simulator (docs/simulator.md, "The MuJoCo engine"): the task's scene exported to MJCF
// (sim/mjcf_export.h) with the true hole at X_NT, loaded from memory, and stepped by mj_step
// under the controller's generalized force — the same ideal-decoupling plant as
// sim::FreeBodyPlant, with the same controller model (control::MakeFreeBody / MakeFreeBody2d
// with W = N), the same joint coordinates, and the same wrist sensor (sim/ft_sensor.h, noise
// from the same seed) reading the contact wrench that MuJoCo's contacts exert on the peg,
// averaged over each MuJoCo step, at the site "wrist" (S).
//
// Each plant owns its mjModel and mjData (nothing is shared between plants), so plants in
// different threads are independent and a rollout's bytes do not depend on the thread count.
// MuJoCo's headers stay in sim/mujoco_plant.cc.
//
// With an arm (MujocoPlantOptions::arm) the scene is export-mjcf --robot's: the peg welded to
// the arm on its mount, the joint coordinates and velocities those of sim::MountPeg's model,
// and Γ the joint torques, applied through the motors — the plant sim::ArmPlant is natively.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "contact/friction_cone.h"
#include "control/plant.h"
#include "control/robot_dynamics.h"
#include "control/robot_model.h"
#include "io/task.h"
#include "sim/arm_mount.h"
#include "sim/ft_sensor.h"

namespace finemotion::sim {

// Whether this build has the MuJoCo engine (FINEMOTION_WITH_MUJOCO), and MuJoCo's version.
bool MujocoAvailable();
std::string MujocoVersion();  // e.g. "2.2.2"; empty without MuJoCo

// Loads MJCF text with mj_loadXML from memory (a heap-allocated mjVFS) and returns what
// MuJoCo said: empty when the model compiled without error or warning, else the first message.
// Warnings are caught through mju_user_warning (installed once by this module when no one else
// has). Throws std::invalid_argument without MuJoCo.
std::string CheckMjcf(const std::string& xml);

struct MujocoPlantOptions {
  double timestep = 2e-4;  // s, MuJoCo's step (sim::MjcfOptions::timestep)
  int ring_segments = 64;  // boxes of a round hole's ring
  ForceTorqueSensorOptions sensor;
  Eigen::Vector3d p_PS = Eigen::Vector3d::Zero();      // m: the sensor point in P
  Eigen::Matrix3d R_PS = Eigen::Matrix3d::Identity();  // the sensor frame in P
  std::optional<ArmMount> arm;  // the arm that holds the peg; unset: the free peg
};

class MujocoPlant final : public control::Plant {
 public:
  // The task's scene with the true hole at X_NT and friction mu, the peg at rest at X_NP_start
  // (in N). Throws std::invalid_argument without MuJoCo, for a scene the export refuses, or
  // when MuJoCo refuses the model (its message).
  MujocoPlant(const io::Task& task, const Eigen::Isometry3d& X_NT, double mu,
              const Eigen::Isometry3d& X_NP_start, const MujocoPlantOptions& options,
              std::uint64_t seed);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  void Read(control::PlantReading& reading) override;
  void Advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) override;

  // The peg (in N): pose, velocity of P's origin, angular velocity.
  Eigen::Isometry3d X_NP() const;
  Eigen::Vector3d v_NP() const;
  Eigen::Vector3d w_N() const;
  double time() const;
  // Of the last MuJoCo step: the contact wrench on the peg about P's origin in N, and the
  // contact state recognised from the contacts that carried a normal force
  // (contact::ClassifyContacts; planar contacts projected onto z = 0).
  const contact::Wrench& contact_wrench_P_N() const { return contact_wrench_P_N_; }
  std::string_view contact_state() const { return contact_state_; }
  double max_contact_force() const { return max_contact_force_; }  // N, over every step
  double max_penetration() const { return max_penetration_; }      // m, deepest contact seen
  double penetration() const { return penetration_; }  // m, deepest contact of the last step
  // MuJoCo steps whose solver used every iteration without meeting its tolerance.
  int failed_solves() const { return failed_solves_; }
  bool diverged() const { return diverged_; }

 private:
  struct Mujoco;  // the mjModel and mjData
  std::unique_ptr<Mujoco> mj_;
  MujocoPlantOptions options_;
  ForceTorqueSensor sensor_;
  bool planar_ = false;
  // With an arm: its model with the peg (sim::MountPeg; the kinematics MuJoCo's equals, to
  // 1e-12, tests/sim/mjcf_arm_test.cc), for the peg's pose and twist from MuJoCo's joints.
  std::optional<control::RobotModel> arm_model_;
  mutable control::RobotData arm_data_;
  Eigen::Vector3d p_PCm_ = Eigen::Vector3d::Zero();
  contact::Wrench contact_wrench_P_N_;
  std::string_view contact_state_ = "none";
  double max_contact_force_ = 0;
  double max_penetration_ = 0;
  double penetration_ = 0;
  int failed_solves_ = 0;
  bool diverged_ = false;
  void ReadContacts();
  control::Vector6 ArmTwist() const;  // (v of P's origin, ω) in N, from MuJoCo's q and q̇
};

}  // namespace finemotion::sim
