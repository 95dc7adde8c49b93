#pragma once
// The arm plant: the joint-space dynamics of a robot model from control/ (A(q) q̈ + b + g =
// Γ + J_cᵀ λ) with the peg rigidly held at its flange, stepped by the same velocity-level
// contact step as the free object (sim/contact_dynamics.h): the contact Jacobian of a contact
// is the flange's point Jacobian at the peg's witness point, so contact impulses enter the
// joint space through J_cᵀ. It implements control::Plant for the plan executor.
//
// Frames (docs/notation.md): the world of the model is the nominal hole frame N (MountPeg
// places the robot's base in it), T the true hole frame (X_NT, unknown to the controller),
// where the contact model works; P the peg frame, a fixed link "peg" of the model.
//
// What it leaves out, for now: joint friction, torque limits of the motors, flexibility of
// the grasp (the peg is rigid in the hand), and the re-check at the end pose that the free
// body makes for features closing within one step (the margin rule covers motion within a
// step; the arm's step is the same 0.5 ms).

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "contact/contact_model.h"
#include "contact/friction_cone.h"
#include "control/plant.h"
#include "control/robot_dynamics.h"
#include "control/robot_model.h"
#include "sim/contact_dynamics.h"
#include "sim/free_body.h"
#include "sim/ft_sensor.h"

namespace finemotion::sim {

// `robot` with its base placed at X_NB in N and the peg (mass properties of `peg`, P's axes)
// fixed to its last link at X_EP, as a link frame named "peg", which becomes the model's tip
// frame (the controller's default link). Gravity stays the robot's.
control::RobotModel MountPeg(const control::RobotModel& robot, const Eigen::Isometry3d& X_NB,
                             const Eigen::Isometry3d& X_EP, const RigidBodyParams& peg);

// Joint coordinates that put the peg frame at X_NP (damped least squares from q_seed on the
// full 6-D pose error). Throws std::invalid_argument when it does not converge to 1e-9 m and
// 1e-9 rad (a pose out of reach).
control::VectorX SolvePegPose(const control::RobotModel& model, const Eigen::Isometry3d& X_NP,
                              const control::VectorX& q_seed);

// The twist (v of P's origin, ω) in the model's world of the peg frame (the model's tip frame)
// at joint state (q, v), through `data`'s buffers.
control::Vector6 PegTwist(const control::RobotModel& model,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v, control::RobotData& data);

struct ArmPlantOptions {
  double mu = 0.3;         // Coulomb coefficient at every contact
  double sim_step = 5e-4;  // s, as FreeBodyPlantOptions::sim_step
  ContactDynamicsOptions contact;
  // The margin rule of FreeBodyOptions, with the peg's bounding radius.
  double margin_speed_factor = 2;
  double margin_floor = 1e-6;     // m
  double max_penetration = 1e-5;  // m, as FreeBodyOptions::max_penetration
  ForceTorqueSensorOptions sensor;
  Eigen::Vector3d p_PS = Eigen::Vector3d::Zero();      // m, the sensor point in P
  Eigen::Matrix3d R_PS = Eigen::Matrix3d::Identity();  // the sensor frame in P
};

class ArmPlant final : public control::Plant {
 public:
  // `model` from MountPeg (its tip frame is the peg); `contacts` works in T; q0 (nq) at rest.
  // Throws std::invalid_argument for sizes that do not match or invalid options.
  ArmPlant(control::RobotModel model, std::shared_ptr<const contact::ContactModel> contacts,
           const Eigen::Isometry3d& X_NT, double bounding_radius,
           const Eigen::Ref<const Eigen::VectorXd>& q0, const ArmPlantOptions& options,
           std::uint64_t seed);

  void Read(control::PlantReading& reading) override;
  void Advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) override;

  // One simulator step of length h under the joint torques tau (also what Advance runs).
  void Step(const Eigen::Ref<const Eigen::VectorXd>& tau, double h);

  const control::RobotModel& model() const { return model_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  double time() const { return time_; }
  Eigen::Isometry3d X_TP() const;  // the peg in the true hole frame
  const contact::Wrench& contact_wrench_P_N() const { return contact_wrench_P_N_; }
  std::string_view contact_state() const { return contact_state_; }
  double max_contact_force() const { return max_contact_force_; }
  int failed_solves() const { return failed_solves_; }
  const ContactStepResult& last_solve() const { return last_solve_; }
  // The motion diverged (a non-finite state): the plant keeps the last finite state, stops
  // moving, and reads non-finite joint values so that a controller faults (unstable).
  bool diverged() const { return diverged_; }

 private:
  control::RobotModel model_;
  mutable control::RobotData data_;
  std::shared_ptr<const contact::ContactModel> contacts_;
  Eigen::Isometry3d X_NT_;
  double bounding_radius_;
  ArmPlantOptions options_;
  ForceTorqueSensor sensor_;
  int peg_frame_ = 0;
  Eigen::VectorXd q_, v_;
  double time_ = 0;
  contact::Wrench contact_wrench_P_N_;
  std::string_view contact_state_ = "none";
  double max_contact_force_ = 0;
  int failed_solves_ = 0;
  bool diverged_ = false;
  ContactStepResult last_solve_;
  ContactWarmStart warm_;  // the contact LCP's active set, step to step
};

}  // namespace finemotion::sim
