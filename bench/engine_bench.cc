// Native against MuJoCo on the same 3D scene and through the same plant interface
// (control::Plant, docs/simulator.md "The MuJoCo engine"): one iteration is one 1 ms control
// period of Advance, i.e. two 0.5 ms native steps (sim::FreeBodyPlant: contact query, LCP by
// Lemke, integration, sensor) or five 0.2 ms MuJoCo steps (sim::MujocoPlant: mj_step on the
// exported scene, contact forces, sensor). Simulated time per CPU time is what a campaign
// pays, so the periods compare directly.
//
//   BM_SimStep3D/native, /mujoco: the cylinder (r 10 mm) of cylinder_peg_in_hole.yaml 8 mm
//     deep in its 20 um-clearance bore, pushed by (2, 1, -5) N at its bottom centre: sliding
//     down the wall, in contact every step. The scene restarts every 20 periods (outside the
//     timing) so that the peg stays in the bore.
//   BM_ArmPeriod3D/native, /mujoco: the same peg held by arm7 on the standard mount
//     (sim/arm_mount.h), 5 mm deep and 20 um off the axis, under the joint torques
//     g(q0) + J_P(q0)^T (2 N toward the wall, 1 N down), held: sim::ArmPlant against
//     sim::MujocoPlant on export-mjcf --robot's scene (DESIGN.md: the 3D step with an arm).

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "contact/analytic_contact.h"
#include "control/robot_dynamics.h"
#include "control/robot_loader.h"
#include "io/task_loader.h"
#include "sim/arm_mount.h"
#include "sim/arm_plant.h"
#include "sim/free_body.h"
#include "sim/free_body_plant.h"
#include "sim/mujoco_plant.h"
#include "sim/scene.h"

namespace {

using namespace finemotion;

constexpr int kRestart = 20;      // periods: 20 ms, the peg slides about 10 mm
constexpr double kPeriod = 1e-3;  // s

io::Task Task() {
  return io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/cylinder_peg_in_hole.yaml");
}

Eigen::Isometry3d Start() {
  Eigen::Isometry3d X_NP = Eigen::Isometry3d::Identity();
  X_NP.translation() = Eigen::Vector3d(0, 0, -8e-3);
  return X_NP;
}

Eigen::VectorXd Push() {
  Eigen::VectorXd tau(6);
  tau << 2, 1, -5, 0, 0, 0;  // N at P, in N
  return tau;
}

// Advances the plant `make` builds one period per iteration, rebuilding it (untimed) every
// kRestart periods; each build runs three warm-up periods first: from the upright centred
// start the whole bore is within reach, after them the peg leans on the wall, the state
// measured here.
template <typename Make>
void RunPeriods(benchmark::State& state, const Make& make, const Eigen::VectorXd& tau = Push()) {
  auto build = [&] {
    auto plant = make();
    for (int i = 0; i < 3; ++i) plant->Advance(tau, kPeriod);
    return plant;
  };
  auto plant = build();
  int periods = 0;
  for (auto _ : state) {
    if (periods == kRestart) {
      state.PauseTiming();
      plant = build();
      periods = 0;
      state.ResumeTiming();
    }
    plant->Advance(tau, kPeriod);
    ++periods;
    benchmark::DoNotOptimize(plant->contact_wrench_P_N().force.data());
  }
}

void BM_SimStep3DNative(benchmark::State& state) {
  const io::Task task = Task();
  sim::Scene scene(task);
  RunPeriods(state, [&] {
    scene.Reset(sim::FreeBodyState::AtRest(Start()));
    return std::make_unique<sim::FreeBodyPlant>(scene, sim::FreeBodyPlantOptions(), 1);
  });
}

void BM_SimStep3DMujoco(benchmark::State& state) {
  if (!sim::MujocoAvailable()) {
    state.SkipWithError("this build has no MuJoCo (FINEMOTION_WITH_MUJOCO)");
    return;
  }
  const io::Task task = Task();
  RunPeriods(state, [&] {
    return std::make_unique<sim::MujocoPlant>(task, Eigen::Isometry3d::Identity(),
                                              task.friction.low, Start(), sim::MujocoPlantOptions(),
                                              1);
  });
}

// The arm scene of BM_ArmPeriod3D: its mount, start configuration and held torques.
struct ArmScene {
  io::Task task = Task();
  sim::ArmMount mount = sim::StandardMount(control::LoadRobot("arm7"), task);
  sim::RigidBodyParams peg = sim::MakePegBody(task.peg, 3);
  control::RobotModel model = sim::MountPeg(mount.robot, mount.X_NB, mount.X_EP, peg);
  Eigen::Isometry3d X_NP{Eigen::Translation3d(2e-5, 0, -5e-3)};
  control::VectorX q0 = sim::SolvePegPose(model, X_NP, mount.q_seed);
  Eigen::VectorXd Torques() const {
    control::RobotData data = control::MakeData(model);
    control::Jacobian J;
    control::CalcJointSpaceModel(model, q0, control::VectorX::Zero(model.nv), data);
    control::CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
    return Eigen::VectorXd(data.gravity) +
           Eigen::MatrixXd(J.topRows<3>()).transpose() * Eigen::Vector3d(2, 0, -1);
  }
};

void BM_ArmPeriod3DNative(benchmark::State& state) {
  const ArmScene s;
  const auto contacts = std::make_shared<contact::AnalyticContact>(s.task);
  RunPeriods(
      state,
      [&] {
        return std::make_unique<sim::ArmPlant>(s.model, contacts, Eigen::Isometry3d::Identity(),
                                               s.peg.bounding_radius, s.q0, sim::ArmPlantOptions(),
                                               1);
      },
      s.Torques());
}

void BM_ArmPeriod3DMujoco(benchmark::State& state) {
  if (!sim::MujocoAvailable()) {
    state.SkipWithError("this build has no MuJoCo (FINEMOTION_WITH_MUJOCO)");
    return;
  }
  const ArmScene s;
  sim::MujocoPlantOptions options;
  options.arm = s.mount;
  RunPeriods(
      state,
      [&] {
        return std::make_unique<sim::MujocoPlant>(s.task, Eigen::Isometry3d::Identity(),
                                                  s.task.friction.low, s.X_NP, options, 1);
      },
      s.Torques());
}

BENCHMARK(BM_SimStep3DNative)->Name("BM_SimStep3D/native");
BENCHMARK(BM_SimStep3DMujoco)->Name("BM_SimStep3D/mujoco");
BENCHMARK(BM_ArmPeriod3DNative)->Name("BM_ArmPeriod3D/native");
BENCHMARK(BM_ArmPeriod3DMujoco)->Name("BM_ArmPeriod3D/mujoco");

}  // namespace
