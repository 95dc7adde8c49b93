// Simulator step cost with the arm plant (DESIGN.md: the 3D peg-in-hole step with an arm must
// beat MuJoCo on the same scene; that comparison comes with the MuJoCo engine):
//   BM_SimStep/arm3d: one 0.5 ms ArmPlant::Step of arm7 holding the 20 mm cylinder peg inside
//     the 20 µm-clearance bore, pushed against the wall and down through its joints: the
//     joint-space model (A, b, g), the contact query, the flange's contact Jacobians and the
//     LCP. The plant is restarted every kRestart steps (outside the timing) so that every
//     sample is in contact.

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

namespace {

using namespace finemotion;

constexpr int kRestart = 1000;  // steps: 0.5 s, the peg slides about 2 mm down the bore

void BM_SimStepArm3d(benchmark::State& state) {
  const io::Task task =
      io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/cylinder_peg_in_hole.yaml");
  const sim::ArmMount mount = sim::StandardMount(control::LoadRobot("arm7"), task);
  const sim::RigidBodyParams peg = sim::MakePegBody(task.peg, 3);
  const control::RobotModel model = sim::MountPeg(mount.robot, mount.X_NB, mount.X_EP, peg);
  const control::VectorX& seed = mount.q_seed;
  // 5 mm deep, 20 µm off the axis: the side on the bore wall.
  const Eigen::Isometry3d X_NP(Eigen::Translation3d(2e-5, 0, -5e-3));
  const control::VectorX q0 = sim::SolvePegPose(model, X_NP, seed);
  const auto contacts = std::make_shared<contact::AnalyticContact>(task);
  control::RobotData data = control::MakeData(model);
  control::Jacobian J;
  auto make_plant = [&] {
    return std::make_unique<sim::ArmPlant>(model, contacts, Eigen::Isometry3d::Identity(),
                                           peg.bounding_radius, q0, sim::ArmPlantOptions(), 1);
  };
  std::unique_ptr<sim::ArmPlant> plant = make_plant();
  // Γ = g(q0) + J_P(q0)ᵀ (2 N toward the wall, 1 N down), held: the timing is the plant's
  // step alone.
  control::CalcJointSpaceModel(model, q0, control::VectorX::Zero(7), data);
  control::CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
  const Eigen::VectorXd tau =
      Eigen::VectorXd(data.gravity) +
      Eigen::MatrixXd(J.topRows<3>()).transpose() * Eigen::Vector3d(2, 0, -1);
  int steps = 0;
  long contacts_seen = 0;
  for (auto _ : state) {
    if (steps == kRestart) {
      state.PauseTiming();
      plant = make_plant();
      steps = 0;
      state.ResumeTiming();
    }
    plant->Step(tau, 5e-4);
    contacts_seen += plant->contact_state() != "none";
    ++steps;
  }
  state.counters["in_contact"] =
      benchmark::Counter(static_cast<double>(contacts_seen) / state.iterations());
}

BENCHMARK(BM_SimStepArm3d)->Name("BM_SimStep/arm3d");

}  // namespace
