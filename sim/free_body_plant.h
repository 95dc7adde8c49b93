#pragma once
// The free-object plant of the plan executor (control/plant.h) on the native simulator: the
// peg of a Scene driven directly by the controller's generalized force — the ideal-decoupling
// plant, PHYSICS.md §9 — read through a wrist force/torque sensor.
//
// The controller's model is control::MakeFreeBody (spatial: q = p_WP and the quaternion
// w x y z of P, v = (v_WP, ω) in W, Γ = (f, τ about P's origin) in W) or MakeFreeBody2d
// (planar: q = (x, y, θ) of P, v their rates, Γ = (f_x, f_y, τ_z about P's origin)); W is the
// nominal hole frame N. MakeFreeBodyModel gives that model with the simulated body's mass
// properties (a perfect estimate; a trial may perturb it).
//
// The sensor measures the wrench the peg exerts on the hole part (the negative of the contact
// wrench on the peg), averaged over each simulator step, moved to the sensor point S fixed in
// P and expressed in S — what a wrist sensor would read with the grasp's inertia compensated.

#include <Eigen/Geometry>
#include <cstdint>
#include <string_view>

#include "control/plant.h"
#include "control/robot_model.h"
#include "sim/free_body.h"
#include "sim/ft_sensor.h"
#include "sim/scene.h"

namespace finemotion::sim {

// A speed no part of an assembly reaches (m/s): a state beyond it, or a non-finite one, is a
// numerical runaway (an unstable controller), and the plants stop there rather than feed it
// to the contact model.
inline constexpr double kRunawaySpeed = 100;
bool Runaway(const FreeBodyState& state);

// The wrench the peg exerts on the hole part, as a sensor at S (p_NS, axes R_NS) reads it,
// from the contact wrench on the peg about its origin P (p_NP), all in N. Both plants use it.
Vector6 SensorWrench(const contact::Wrench& on_peg_P_N, const Eigen::Vector3d& p_NP,
                     const Eigen::Vector3d& p_NS, const Eigen::Matrix3d& R_NS);

// The controller's model of the body: mass, centre of mass and inertia of `body`, frame
// "object" = P; gravity along −y (planar) or −z (spatial), as the scene's default.
control::RobotModel MakeFreeBodyModel(const RigidBodyParams& body);

struct FreeBodyPlantOptions {
  double sim_step = 5e-4;  // s: the simulator's step; a control period is split into
                           // round(period / sim_step) steps (at least one)
  ForceTorqueSensorOptions sensor;
  Eigen::Vector3d p_PS = Eigen::Vector3d::Zero();      // m: the sensor point in P
  Eigen::Matrix3d R_PS = Eigen::Matrix3d::Identity();  // the sensor frame in P
};

class FreeBodyPlant final : public control::Plant {
 public:
  // The scene must outlive the plant; its present state is where the plant starts. Throws
  // std::invalid_argument for a non-positive sim_step or invalid sensor options.
  FreeBodyPlant(Scene& scene, const FreeBodyPlantOptions& options, std::uint64_t seed);

  void Read(control::PlantReading& reading) override;
  void Advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) override;

  // Of the last simulator step: the step itself, the mean contact wrench on the peg about
  // P's origin in N, the contact state recognised.
  const SceneStep& last_step() const { return last_step_; }
  const contact::Wrench& contact_wrench_P_N() const { return contact_wrench_P_N_; }
  std::string_view contact_state() const { return contact_state_; }
  // The largest norm of the total contact force on the peg (N), over every step so far.
  double max_contact_force() const { return max_contact_force_; }
  // LCP steps that did not solve to their tolerance (ContactSolveStatus other than kOk).
  int failed_solves() const { return failed_solves_; }
  const Scene& scene() const { return scene_; }
  // The motion ran away (Runaway): the plant keeps the last sane state, stops moving, and
  // reads a non-finite joint value so that the controller faults (unstable).
  bool diverged() const { return diverged_; }

 private:
  Scene& scene_;
  FreeBodyPlantOptions options_;
  ForceTorqueSensor sensor_;
  bool planar_ = false;
  SceneStep last_step_;
  contact::Wrench contact_wrench_P_N_;
  std::string_view contact_state_ = "none";
  double max_contact_force_ = 0;
  int failed_solves_ = 0;
  bool diverged_ = false;
};

}  // namespace finemotion::sim
