// The MuJoCo plant (sim/mujoco_plant.h) against physical laws and the native plant.

#include "sim/mujoco_plant.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "control/plan_file.h"
#include "control/robot_dynamics.h"
#include "control/robot_loader.h"
#include "io/task_loader.h"
#include "sim/arm_mount.h"
#include "sim/arm_plant.h"
#include "sim/free_body.h"
#include "sim/free_body_plant.h"
#include "sim/rollout.h"
#include "sim/scene.h"

namespace finemotion::sim {
namespace {

// MuJoCo's multiccd tilts the normals of a cylinder's extra contact points by 1e-3 rad
// (sim/mujoco_plant.cc), which push it sideways, and its soft friction creeps: the lateral
// resultant is not zero as a rigid contact's is, but stays within a few 1e-3 of the weight
// (the tilt times the normal forces, which sum to the weight). Boxes on boxes have exact
// face normals and no such push.
constexpr double kLateralTol = 5e-3;  // of the weight

io::Task Shipped(const std::string& name) {
  return io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/" + name);
}

TEST(MujocoPlant, PegRestingOnTheBottomCarriesItsWeight) {
  for (const char* name :
       {"cylinder_peg_in_hole.yaml", "box_peg_in_hole.yaml", "planar_peg_in_hole.yaml"}) {
    SCOPED_TRACE(name);
    const io::Task task = Shipped(name);
    const int dim = task.dimension;
    const Eigen::Vector3d up = dim == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    Eigen::Isometry3d X_NP = Eigen::Isometry3d::Identity();
    X_NP.translation() = -task.hole->depth * up;  // touching the bottom
    MujocoPlant plant(task, Eigen::Isometry3d::Identity(), 0.3, X_NP, MujocoPlantOptions(), 1);
    const Eigen::VectorXd tau = Eigen::VectorXd::Zero(dim == 2 ? 3 : 6);
    for (int i = 0; i < 300; ++i) plant.Advance(tau, 1e-3);  // 0.3 s: settled
    const double weight = task.peg.mass * 9.81;
    // Newton: at rest the contacts carry the weight, upward on the peg.
    const Eigen::Vector3d f = plant.contact_wrench_P_N().force;
    EXPECT_NEAR(f.dot(up), weight, 1e-3 * weight);
    EXPECT_NEAR((f - f.dot(up) * up).norm(), 0, kLateralTol * weight);
    // The soft contact sinks in under the weight (a rigid one would not): at rest tens of
    // nanometres with the export's solref / solimp (docs/simulator.md), a small part of the
    // finest clearance, 1 um; on the way there, while the force builds up, more.
    EXPECT_GT(plant.penetration(), 0);
    EXPECT_LT(plant.penetration(), 1e-7);
    EXPECT_GE(plant.max_penetration(), plant.penetration());
    EXPECT_EQ(plant.contact_state(), dim == 2 ? "line" : "face");
    EXPECT_FALSE(plant.diverged());
    EXPECT_NEAR(plant.time(), 0.3, 1e-12);
  }
}

// The shipped plans in the nominal world on both engines. The 3D guarded insertion succeeds
// on both. The planar one-point plan runs the same phases on both (approach, the corner's
// landing in the window, the pivot about the mouth edge, the insertion), and then, in 20 um
// of clearance, the native peg slides in where MuJoCo's soft contacts hold it wedged
// (docs/simulator.md, "Native against MuJoCo": rigid-body wedging is not unique). And a
// MuJoCo rollout twice: the same bytes (one mjModel and mjData per plant).
TEST(MujocoRollout, ShippedPlansOnBothEngines) {
  struct Case {
    const char* task;
    const char* plan;
    bool both_succeed;
  };
  for (const Case c : {Case{"planar_peg_in_hole.yaml", "planar_one_point.json", false},
                       Case{"cylinder_peg_in_hole.yaml", "guarded_insertion_3d.json", true}}) {
    SCOPED_TRACE(c.task);
    const io::Task task = Shipped(c.task);
    const control::Plan plan =
        control::ReadPlan(std::string(FINEMOTION_SOURCE_DIR) + "/data/plans/" + c.plan);
    RolloutOptions options;
    const RolloutResult native = RunRollout(task, plan, options);
    options.engine = Engine::kMujoco;
    const RolloutResult mujoco = RunRollout(task, plan, options);
    EXPECT_TRUE(native.success) << native.detail;
    EXPECT_EQ(mujoco.success, c.both_succeed) << mujoco.detail;
    EXPECT_EQ(native.phases, mujoco.phases);
    if (mujoco.max_force > 0) {
      EXPECT_GT(mujoco.max_penetration, 0);  // soft
    }
    EXPECT_EQ(native.max_penetration, 0);
    const RolloutResult again = RunRollout(task, plan, options);
    EXPECT_EQ(again.time, mujoco.time);
    EXPECT_EQ(again.max_force, mujoco.max_force);
    EXPECT_EQ(again.final_depth, mujoco.final_depth);
  }
}

// The arm on MuJoCo (export-mjcf --robot's scene): under Γ = g(q) from our own model the arm
// stays where it is (MuJoCo's g(q) is ours, tests/sim/mjcf_arm_test.cc), while under Γ = 0 it
// falls; the peg's pose and twist the plant reports are MuJoCo's joints through our kinematics.
TEST(MujocoArm, GravityCompensationHoldsTheArmAtRest) {
  const io::Task task = Shipped("cylinder_peg_in_hole.yaml");
  MujocoPlantOptions options;
  options.arm = StandardMount(control::LoadRobot("arm7"), task);
  const Eigen::Isometry3d X_NP(Eigen::Translation3d(0, 0, 0.02));  // 2 cm above the mouth
  const control::RobotModel model =
      MountPeg(options.arm->robot, options.arm->X_NB, options.arm->X_EP, MakePegBody(task.peg, 3));
  control::RobotData data = control::MakeData(model);
  for (const bool compensate : {true, false}) {
    MujocoPlant plant(task, Eigen::Isometry3d::Identity(), 0.3, X_NP, options, 1);
    EXPECT_LT((plant.X_NP().translation() - X_NP.translation()).norm(), 1e-9);
    control::PlantReading reading;
    plant.Read(reading);
    const Eigen::VectorXd q0 = reading.q;
    ASSERT_EQ(q0.size(), 7);
    for (int k = 0; k < 200; ++k) {  // 0.2 s
      plant.Read(reading);
      control::CalcForwardKinematics(model, reading.q, data);
      control::CalcGravity(model, data);
      const Eigen::VectorXd tau =
          compensate ? Eigen::VectorXd(data.gravity) : Eigen::VectorXd::Zero(7);
      plant.Advance(tau, 1e-3);
    }
    plant.Read(reading);
    const double drift = (reading.q - q0).cwiseAbs().maxCoeff();
    if (compensate) {
      EXPECT_LT(drift, 1e-7) << "rad";
      EXPECT_LT(plant.v_NP().norm(), 1e-6);
      EXPECT_EQ(plant.contact_state(), "none");
    } else {
      EXPECT_GT(drift, 1e-2) << "rad: the arm must fall without its gravity torques";
    }
  }
}

// The native arm test's rollout (tests/sim/arm_plant_test.cc) on MuJoCo: the 3D guarded
// insertion inside the direct window, with the arm holding the tilt, succeeds on both engines
// through the same phases.
TEST(MujocoArm, GuardedInsertionInsideTheDirectWindowSucceedsOnBothEngines) {
  const io::Task task = Shipped("cylinder_peg_in_hole.yaml");
  control::Plan plan = control::ReadPlan(std::string(FINEMOTION_SOURCE_DIR) +
                                         "/data/plans/guarded_insertion_3d.json");
  for (control::Phase& phase : plan.phases) {
    if (phase.gains) {
      phase.gains->kvf_force /= 10;
      phase.gains->kvf_moment /= 10;
    }
    phase.spec.sigma_tau = Eigen::Vector3d::Ones();
  }
  RolloutOptions options;
  options.X_NT = Eigen::Translation3d(1e-5, 0, 0) * Eigen::Isometry3d::Identity();
  options.arm = StandardMount(control::LoadRobot("arm7"), task);
  const RolloutResult native = RunRollout(task, plan, options);
  options.engine = Engine::kMujoco;
  const RolloutResult mujoco = RunRollout(task, plan, options);
  EXPECT_TRUE(native.success) << native.detail;
  EXPECT_TRUE(mujoco.success) << mujoco.detail;
  EXPECT_EQ(mujoco.phases, native.phases);
  EXPECT_GE(mujoco.final_depth, plan.success.depth);
}

// 1 um on 10 mm: the native engine resolves it, MuJoCo's soft contact does not. A cylinder
// (r = 10 mm), its hole 1 um wider (a fit) or 1 um narrower (an interference no rigid peg
// enters). The ring has 256 boxes, so that its corners add 0.75 um of play at most: the rest
// is the soft contact.
//  - the fit: the peg 1 mm inside the bore, pressed on the wall by 1 N and down by 5 N for
//    0.3 s: it slides down the wall; how deep does the contact sink in?
//  - the interference: the peg centred 0.1 mm above the mouth, pushed down by 5 N: does it
//    stay on the mouth?
struct Outcome {
  double depth = 0;        // m, of P below the mouth at the end
  double penetration = 0;  // m, deepest contact that carried force
};

io::Task OneMicrometreTask(double clearance) {
  io::Task task = Shipped("cylinder_peg_in_hole.yaml");
  task.hole->radius = task.peg.radius + clearance;
  task.friction = {0.3, 0.3};
  return task;
}

constexpr double kFit = 1e-6, kInterference = -1e-6;  // m, radial
constexpr int kPeriods = 60;                          // of 1 ms

Eigen::Isometry3d StartFor(double clearance) {
  Eigen::Isometry3d X_NP = Eigen::Isometry3d::Identity();
  X_NP.translation().z() = clearance > 0 ? -1e-3 : 1e-4;
  return X_NP;
}

Eigen::VectorXd PushFor(double clearance) {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
  tau << (clearance > 0 ? 1.0 : 0.0), 0, -5, 0, 0, 0;  // N at P, in N
  return tau;
}

Outcome RunMujoco(double clearance) {
  MujocoPlantOptions options;
  options.ring_segments = 128;
  MujocoPlant plant(OneMicrometreTask(clearance), Eigen::Isometry3d::Identity(), 0.3,
                    StartFor(clearance), options, 1);
  for (int i = 0; i < kPeriods; ++i) plant.Advance(PushFor(clearance), 1e-3);
  return {-plant.X_NP().translation().z(), plant.max_penetration()};
}

Outcome RunNative(double clearance) {
  Scene scene(OneMicrometreTask(clearance));
  scene.Reset(FreeBodyState::AtRest(StartFor(clearance)));
  FreeBodyPlant plant(scene, FreeBodyPlantOptions(), 1);
  Outcome o;
  for (int i = 0; i < kPeriods; ++i) {
    plant.Advance(PushFor(clearance), 1e-3);
    const FreeBodyStepResult& step = plant.last_step().true_frame;
    for (const AppliedContact& c : step.contacts) {
      if (c.impulse.normal > 0) o.penetration = std::max(o.penetration, -c.contact.gap);
    }
  }
  o.depth = -scene.state_N().p_HP.z();
  return o;
}

TEST(MujocoResolution, OneMicrometre) {
  const Outcome native_fit = RunNative(kFit), native_interference = RunNative(kInterference);
  const Outcome mujoco_fit = RunMujoco(kFit), mujoco_interference = RunMujoco(kInterference);
  std::printf("native: fit depth %.4g m pen %.3g m; interference depth %.4g m pen %.3g m\n",
              native_fit.depth, native_fit.penetration, native_interference.depth,
              native_interference.penetration);
  std::printf("mujoco: fit depth %.4g m pen %.3g m; interference depth %.4g m pen %.3g m\n",
              mujoco_fit.depth, mujoco_fit.penetration, mujoco_interference.depth,
              mujoco_interference.penetration);
  // Native: the fit slides down the wall into the bore, its contacts within the simulator's
  // bound (0.1 um, docs/simulator.md); the interference holds the peg on the mouth.
  EXPECT_GT(native_fit.depth, 10e-3);
  EXPECT_LT(native_fit.penetration, 1e-7);
  EXPECT_LT(native_interference.depth, 1e-7);
  // MuJoCo: the contacts sink deeper than the clearance itself, and the peg enters the
  // interference fit no rigid peg enters. It cannot tell the two apart by a micrometre.
  EXPECT_GT(mujoco_fit.penetration, 1e-6);
  EXPECT_GT(mujoco_interference.depth, 1e-6);
}

}  // namespace
}  // namespace finemotion::sim
