// The arm plant against physical laws and closed forms: the peg mounted on arm7 reaches the
// pose the IK asked for; with Γ = g(q) and no contact the arm stays exactly at rest; pressing
// the peg onto the hole part's top surface with Γ = g(q) + J_Pᵀ (0, 0, −F) settles at a
// contact force F (static balance through the contact Jacobian); and a rollout of the 3D
// guarded insertion with the arm inside the direct window ends in success, like the
// free-object rollout; a runaway ends as unstable with finite numbers.

#include "sim/arm_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "contact/analytic_contact.h"
#include "control/plan_executor.h"
#include "control/plan_file.h"
#include "control/robot_loader.h"
#include "io/task_loader.h"
#include "sim/arm_mount.h"
#include "sim/rollout.h"

namespace finemotion::sim {
namespace {

std::string DataPath(const std::string& relative) {
  return std::string(FINEMOTION_SOURCE_DIR) + "/" + relative;
}

// arm7 above the hole on the standard mount (sim/arm_mount.h): its flange points down at
// about (0.56, 0, 0.54) m from the base at the ready posture (0, 0, 0, −1.8, 0, 1.8, 0.785).
ArmMount Arm7Mount(const io::Task& task) { return StandardMount(control::LoadRobot("arm7"), task); }

struct ArmScene {
  io::Task task;
  control::RobotModel model;
  control::VectorX q0;
  std::shared_ptr<contact::AnalyticContact> contacts;
};

ArmScene MakeScene(const Eigen::Isometry3d& X_NP) {
  ArmScene s;
  s.task = io::LoadTask(DataPath("data/tasks/cylinder_peg_in_hole.yaml"));
  const ArmMount mount = Arm7Mount(s.task);
  s.model = MountPeg(mount.robot, mount.X_NB, mount.X_EP, MakePegBody(s.task.peg, 3));
  s.q0 = SolvePegPose(s.model, X_NP, mount.q_seed);
  s.contacts = std::make_shared<contact::AnalyticContact>(s.task);
  return s;
}

TEST(ArmPlant, TheInverseKinematicsReachesThePegPose) {
  Eigen::Isometry3d X_NP = Eigen::Translation3d(0.001, -0.002, 0.005) *
                           Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()) *
                           Eigen::Isometry3d::Identity();
  const ArmScene s = MakeScene(X_NP);
  control::RobotData data = control::MakeData(s.model);
  control::CalcForwardKinematics(s.model, s.q0, data);
  const Eigen::Isometry3d X = control::CalcLinkPose(s.model, data, s.model.tip_frame);
  EXPECT_LT((X.translation() - X_NP.translation()).norm(), 1e-9);
  EXPECT_LT((X.linear() - X_NP.linear()).norm(), 1e-8);
  EXPECT_EQ(s.model.frames[s.model.tip_frame].name, "peg");
}

TEST(ArmPlant, GravityCompensationHoldsTheArmExactlyAtRest) {
  const Eigen::Isometry3d X_NP(Eigen::Translation3d(0, 0, 0.02));
  const ArmScene s = MakeScene(X_NP);
  ArmPlant plant(s.model, s.contacts, Eigen::Isometry3d::Identity(), 0.05, s.q0, ArmPlantOptions(),
                 1);
  control::RobotData data = control::MakeData(s.model);
  for (int k = 0; k < 200; ++k) {
    control::CalcJointSpaceModel(s.model, plant.q(), plant.v(), data);
    plant.Step(Eigen::VectorXd(data.gravity), 5e-4);
  }
  EXPECT_LT(plant.v().norm(), 1e-9);
  EXPECT_LT((plant.q() - Eigen::VectorXd(s.q0)).norm(), 1e-9);
  EXPECT_EQ(plant.contact_state(), "none");
}

TEST(ArmPlant, AForceSetPointOnTheTopSurfaceSettlesThroughTheContactJacobian) {
  // The peg upright 1 µm above the top surface beside the hole (15 mm off the axis). The
  // hybrid controller pushes down with f_D = 5 N (force PI on the sensed force) and holds
  // x, y and the orientation: at rest the contact force through the flange's contact
  // Jacobian must be the set-point, and the peg must rest on the surface.
  const double force = 5;  // N
  const Eigen::Isometry3d X_NP(Eigen::Translation3d(0.015 + 0.0101, 0, 1e-6));
  const ArmScene s = MakeScene(X_NP);
  ArmPlant plant(s.model, s.contacts, Eigen::Isometry3d::Identity(), 0.05, s.q0, ArmPlantOptions(),
                 1);
  control::Plan plan;
  plan.task.dimension = 3;
  plan.limits.force = 50;
  plan.limits.moment = 5;
  plan.limits.time = 10;
  control::Phase press;
  press.name = "press";
  press.spec.sigma_f = Eigen::Vector3d(1, 1, 0);
  press.position_relative = true;
  press.orientation_from_current = true;
  press.spec.force.start = Eigen::Vector3d(0, 0, -force);
  control::Guard done;
  done.kind = control::Guard::Kind::kTimeout;
  done.after = 2;
  done.next = "success";
  press.guards = {done};
  plan.phases = {press};
  control::HybridControllerOptions options;
  options.posture = s.q0;
  options.posture_kp = 25;
  control::PlanExecutor executor(plan, s.model, options);
  // The contact force averaged over the last 0.5 s (the control steps see one simulator
  // step's mean each).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int samples = 0;
  const control::ExecutionResult& result = control::RunPlan(
      executor, plant, [&](const control::PlantReading& r, const control::VectorX&) {
        if (r.time < 1.5) return;
        sum += plant.contact_wrench_P_N().force;
        ++samples;
      });
  ASSERT_EQ(result.status, control::ExecutionStatus::kSucceeded) << result.detail;
  ASSERT_GT(samples, 400);
  const Eigen::Vector3d mean = sum / samples;
  EXPECT_NEAR(mean.z(), force, 1e-2 * force);
  EXPECT_LT(mean.head<2>().norm(), 0.3 * force);  // inside the cone (mu = 0.3)
  EXPECT_NE(plant.contact_state(), "none");
  // Rigid contact: the peg rests on the surface, never below it by more than the bound.
  EXPECT_GT(plant.X_TP().translation().z(), -1e-7);
  EXPECT_LT(plant.X_TP().translation().z(), 1e-7);
  EXPECT_EQ(plant.failed_solves(), 0);
}

TEST(ArmPlant, GuardedInsertionInsideTheDirectWindowSucceedsLikeTheFreeObject) {
  const io::Task task = io::LoadTask(DataPath("data/tasks/cylinder_peg_in_hole.yaml"));
  const control::Plan plan = control::ReadPlan(DataPath("data/plans/guarded_insertion_3d.json"));
  RolloutOptions options;
  // Inside the direct window (19.6 µm): the peg goes straight in.
  options.X_NT = Eigen::Translation3d(1e-5, 0, 0) * Eigen::Isometry3d::Identity();
  const RolloutResult free_object = RunRollout(task, plan, options);
  options.arm = Arm7Mount(task);
  // The damping of eq. 14 in force-controlled directions is Λ k_vf: the arm's Λ along z is
  // about ten times the 0.2 kg peg's, so a tenth of k_vf gives about the same speed. The arm
  // holds the tilt instead of leaving it to moment control: with the plan's tilt compliance
  // the arm (ten times heavier at O than the peg) jams in 20 µm of clearance where the free
  // object slides in (docs/simulator.md, "Known limits").
  control::Plan arm_plan = plan;
  for (control::Phase& phase : arm_plan.phases) {
    if (phase.gains) {
      phase.gains->kvf_force /= 10;
      phase.gains->kvf_moment /= 10;
    }
    phase.spec.sigma_tau = Eigen::Vector3d::Ones();
  }
  const RolloutResult arm = RunRollout(task, arm_plan, options);
  EXPECT_TRUE(free_object.success) << free_object.detail;
  EXPECT_TRUE(arm.success) << arm.detail;
  EXPECT_EQ(arm.phases, free_object.phases);
  EXPECT_GE(arm.final_depth, plan.success.depth);
}

}  // namespace
}  // namespace finemotion::sim

namespace finemotion::sim {
namespace {

// A phase that makes arm7 run away: force control along z (1 N up, no contact), the tilt
// about x and y left to moment control, and unequal dampings (k_vf 40/s on forces, the
// default 20/s on moments). With the arm's Λ at O coupling z and the tilts, the damping
// Ω̃ Λ F*_s of eq. 14 then has a negative part (docs/control.md, "Damping in force-controlled
// directions"); the rollout must end as unstable with finite numbers, never with NaN or an
// abort in the contact model.
TEST(ArmPlant, ARunawayEndsAsUnstableWithFiniteResults) {
  const io::Task task = io::LoadTask(DataPath("data/tasks/cylinder_peg_in_hole.yaml"));
  control::Plan plan = control::ReadPlan(DataPath("data/plans/guarded_insertion_3d.json"));
  control::Phase up;
  up.name = "up";
  up.position_relative = true;
  up.orientation_from_current = true;
  up.spec.sigma_f = Eigen::Vector3d(1, 1, 0);
  up.spec.sigma_tau = Eigen::Vector3d(0, 0, 1);
  up.spec.force.start = Eigen::Vector3d(0, 0, 1);
  control::ControllerGains gains;
  gains.force_ki = 0;
  gains.kvf_force = 40;
  up.gains = gains;
  control::Guard done;
  done.kind = control::Guard::Kind::kTimeout;
  done.after = 0.5;
  done.next = "success";
  up.guards = {done};
  plan.phases = {up};
  RolloutOptions options;
  options.start_height = 0.02;
  options.arm = Arm7Mount(task);
  const RolloutResult r = RunRollout(task, plan, options);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, control::FailureReason::kUnstable) << r.detail;
  EXPECT_TRUE(std::isfinite(r.final_depth) && std::isfinite(r.final_tilt));
  EXPECT_TRUE(std::isfinite(r.max_force));
}

}  // namespace
}  // namespace finemotion::sim
