#pragma once
// The world as the plan executor sees it (DESIGN.md "Data flow"): something with joint
// coordinates, a wrist force/torque sensor and torque inputs that advances one control period
// at a time. sim/ implements it (the native simulator, later MuJoCo); a user's robot driver
// implements it to run a plan on hardware. Nothing in control/ knows which one it talks to.
//
// Conventions: q (nq) and v (nv) are those of the controller's robot model (for the free
// object: p_WL and the quaternion w x y z, then v_WL and ω in W); the wrench is (f, m) in the
// sensor frame S at S, the wrench the held object exerts on its environment through the
// sensor — the sign of f_D and m_D in a task specification (control/task_specification.h).

#include <Eigen/Core>
#include <string_view>

#include "control/robot_model.h"

namespace finemotion::control {

struct PlantReading {
  double time = 0;                     // s, the plant's clock
  VectorX q;                           // nq
  VectorX v;                           // nv
  Vector6 wrench_S = Vector6::Zero();  // N, N m: the sensor's reading, in S at S
  // The contact state the plant recognises (the names of control::ContactStateNames()), or
  // empty when it cannot tell (a real robot without a state estimator).
  std::string_view contact_state;
};

class Plant {
 public:
  virtual ~Plant() = default;

  // The state at the start of the current control period.
  virtual void Read(PlantReading& reading) = 0;
  // Holds `tau` (nv joint torques / forces) for one control period of `period` seconds and
  // advances the plant by it.
  virtual void Advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) = 0;
};

}  // namespace finemotion::control
