#pragma once
// One rollout: a plan run by the plan executor and the hybrid controller on the free-object
// plant of a task's scene, in one sampled world (the true hole displaced from the nominal one,
// a friction coefficient, a sensor seed), and the verdict of the simulator's truth.
//
// The executor ends a run when a guard says success or failure, or a limit trips. A success
// guard is then checked against the truth: peg_in_hole succeeds when the peg's bottom centre
// is at least success.depth below the TRUE mouth, inside the bore, with its axis within
// success.tilt of the true hole axis; stacking when the peg rests on the base with its axis
// within success.flush_tilt and has slid at most success.sliding since it first touched.
// A success guard the truth disagrees with becomes a failure whose reason the truth gives
// (missed: not in the hole / not on the base; wedged: stuck in two-point contact; slipped:
// slid too far; jammed: any other stop short of success). A failure the plan calls jammed,
// wedged or timeout while the peg never entered the hole (never touched the base) is reported
// as missed.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/plan.h"
#include "control/plan_executor.h"
#include "control/robot_model.h"
#include "io/task.h"
#include "sim/arm_mount.h"
#include "sim/free_body_plant.h"

namespace finemotion::sim {

// The physics under the plan: the native simulator, or MuJoCo (sim/mujoco_plant.h: the same
// free-object plant, controller model and sensor on MuJoCo's dynamics and contacts).
enum class Engine { kNative, kMujoco };
std::string_view ToString(Engine engine);  // "native", "mujoco"
std::optional<Engine> ParseEngine(std::string_view name);

struct RolloutOptions {
  Engine engine = Engine::kNative;
  // The true hole frame T in the nominal one N (the offset the plan does not know).
  Eigen::Isometry3d X_NT = Eigen::Isometry3d::Identity();
  std::uint64_t seed = 1;    // the sensor's noise stream
  std::optional<double> mu;  // unset: the middle of the task's friction range
  FreeBodyPlantOptions plant;
  // The peg's pose in N at the start, at rest; unset: upright on the nominal axis with its
  // bottom centre start_height above the nominal mouth.
  std::optional<Eigen::Isometry3d> X_NP_start;
  double start_height = 5e-3;  // m
  bool record_trace = false;   // keep a TraceSample per control step
  // The controller's estimate of the peg (the plant keeps the true one): its mass and
  // inertia scaled, its centre of mass moved (m, in P). Defaults: a perfect model.
  double estimate_mass_scale = 1;
  Eigen::Vector3d estimate_com_offset = Eigen::Vector3d::Zero();
  std::optional<ArmMount> arm;  // unset: the free-object plant (on either engine)
};

// One control step of a rollout, for traces and figures (in N unless named).
struct TraceSample {
  double time = 0;                                 // s
  Eigen::Vector3d p_NP = Eigen::Vector3d::Zero();  // m, the peg frame's origin
  Eigen::Matrix3d R_NP = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_NP = Eigen::Vector3d::Zero();         // m/s, velocity of P's origin
  Eigen::Vector3d w = Eigen::Vector3d::Zero();            // rad/s
  Eigen::Vector3d p_NO = Eigen::Vector3d::Zero();         // m, the reference point O
  control::Vector6 command_O = control::Vector6::Zero();  // N, N m: F at O (planar rows 0, 1, 5)
  control::Vector6 contact_O = control::Vector6::Zero();  // N, N m: contact wrench on the peg at O
  control::Vector6 sensed_O = control::Vector6::Zero();   // N, N m: the sensed wrench at O
  int phase = 0;                                          // index into plan.phases
  std::string_view contact_state;                         // contact::ContactState's name
};

struct RolloutResult {
  bool success = false;
  control::FailureReason reason = control::FailureReason::kNone;  // when !success
  std::string detail;                                             // one line: how the run ended
  double time = 0;                                                // s
  double max_force = 0;             // N: largest total contact force on the peg
  std::vector<std::string> phases;  // names, in the order visited
  double final_depth = 0;           // m: bottom centre below the true mouth (stacking: 0)
  double final_tilt = 0;            // rad: peg axis to the true hole (base) axis
  double final_sliding = 0;         // m: stacking, slide since first contact
  int failed_solves = 0;            // simulator steps whose LCP missed its tolerance (MuJoCo:
                                    // whose solver used every iteration)
  // m: MuJoCo, the deepest penetration of any contact (a soft contact's); the native engine
  // keeps every gap above -1e-7 m and reports 0.
  double max_penetration = 0;
  control::ExecutionResult execution;
  std::vector<TraceSample> trace;  // when RolloutOptions::record_trace
};

// Throws io::InputError / std::invalid_argument for a plan that does not fit the task
// (control::ValidatePlanForTask) or options the scene rejects (the MuJoCo engine in a build
// without it, or with an arm); never for what happens in the run, which the result reports.
RolloutResult RunRollout(const io::Task& task, const control::Plan& plan,
                         const RolloutOptions& options);

}  // namespace finemotion::sim
