#pragma once
// Where a task's robot stands and how it holds the peg: the mount of an arm in the nominal
// hole frame N (docs/simulator.md, "Arms"). A task file names its robot (`robot:`), not where
// the robot is; the standard mount below is the one convention every command uses, so that
// `simulate`, `verify` and `export-mjcf --robot` put the same arm in the same place.
//
// The standard mount of a robot for a task:
//   - the grasp X_EP: the peg hangs from the robot's last link with its top face on the flange
//     and its axis against the flange's approach axis — spatial arms approach along the last
//     link's z (the flange is FlangeOffset() along it), planar arms along the last link's x;
//   - the ready posture (ReadyPosture) points the flange straight down at the hole, away from
//     singularities;
//   - the base stands level (no rotation: gravity is the robot's own, and planar arms keep
//     their plane) where the ready posture puts the peg, upright, at the nominal start pose.
// The start configuration of a rollout is then the inverse kinematics of the actual start pose
// from the ready posture (SolvePegPose), a small correction for a tilted peg.

#include <Eigen/Geometry>

#include "control/robot_model.h"
#include "io/task.h"

namespace finemotion::sim {

// The arm plant instead of the free object: `robot` (e.g. control::LoadRobot("arm7")) with its
// base at X_NB in the nominal hole frame, holding the peg at X_EP in its last link; the start
// configuration puts the peg at the start pose (SolvePegPose from q_seed), and a redundant
// arm's null-space posture holds it there.
struct ArmMount {
  control::RobotModel robot;
  Eigen::Isometry3d X_NB = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_EP = Eigen::Isometry3d::Identity();
  control::VectorX q_seed;
  double posture_kp = 25;  // 1/s²
  double posture_kv = 10;  // 1/s
};

// The posture the standard mount holds the peg in, rad (m for prismatic joints):
//   arm7      (0, 0, 0, −1.8, 0, 1.8, 0.785): the flange 0.56 m out and 0.54 m up;
//   puma560   (0, −π/2, π, 0, π/2, 0): the wrist centre 0.43 m out, 0.15 m aside, 0.45 m up,
//             the elbow a right angle from its singularity (q3 = atan2(d4, a3) ≈ 92.7°);
//   planar3r  (0.5, −1.5, −π/2 + 1): the tip 0.51 m out, the elbow bent;
// zeros for any other robot (a URDF's own zero posture: it must then point the flange down).
control::VectorX ReadyPosture(const control::RobotModel& robot);

// Distance from the last link's origin to the flange along its approach axis: 0.107 m for arm7
// (its DH table ends at the wrist, as Franka's documentation does), 0 for the others.
double FlangeOffset(const control::RobotModel& robot);

// The standard mount of `robot` (as loaded, base frame = its world W) for `task`, whose peg
// starts upright with its bottom centre start_height above the nominal mouth. Throws
// std::invalid_argument when the robot is not an arm (a joint tree), does not fit the task's
// dimension (a planar task needs a planar arm, a spatial one a spatial arm), or cannot hold the
// peg upright from its ready posture (the inverse kinematics does not converge).
ArmMount StandardMount(const control::RobotModel& robot, const io::Task& task,
                       double start_height = 5e-3);

}  // namespace finemotion::sim
