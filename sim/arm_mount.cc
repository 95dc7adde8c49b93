#include "sim/arm_mount.h"

#include <numbers>
#include <stdexcept>
#include <string>

#include "control/robot_dynamics.h"
#include "sim/arm_plant.h"
#include "sim/free_body.h"

namespace finemotion::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// The peg's start pose of a rollout without one: upright, its bottom centre start_height
// above the nominal mouth (sim::RolloutOptions' default).
Eigen::Isometry3d UprightStart(int dimension, double start_height) {
  Eigen::Isometry3d X_NP = Eigen::Isometry3d::Identity();
  X_NP.translation() =
      start_height * (dimension == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ());
  return X_NP;
}

}  // namespace

control::VectorX ReadyPosture(const control::RobotModel& robot) {
  control::VectorX q = control::VectorX::Zero(robot.nq);
  // By name and size, so that a user's model called "arm7" with other joints gets zeros.
  if (robot.name == "arm7" && robot.nq == 7) {
    q << 0, 0, 0, -1.8, 0, 1.8, 0.785;
  } else if (robot.name == "puma560" && robot.nq == 6) {
    q << 0, -kPi / 2, kPi, 0, kPi / 2, 0;
  } else if (robot.name == "planar3r" && robot.nq == 3) {
    q << 0.5, -1.5, -kPi / 2 + 1;
  }
  return q;
}

double FlangeOffset(const control::RobotModel& robot) {
  return robot.name == "arm7" && robot.nq == 7 ? 0.107 : 0;
}

ArmMount StandardMount(const control::RobotModel& robot, const io::Task& task,
                       double start_height) {
  const std::string who = "the standard mount of " + robot.name;
  if (robot.kind != control::RobotKind::kTree || robot.nv == 0) {
    throw std::invalid_argument(who + ": not an arm (a tree of joints)");
  }
  if (robot.planar != (task.dimension == 2)) {
    throw std::invalid_argument(who + ": a " + (robot.planar ? "planar" : "spatial") +
                                " arm cannot run a dimension-" + std::to_string(task.dimension) +
                                " task");
  }
  ArmMount mount;
  mount.robot = robot;
  mount.q_seed = ReadyPosture(robot);
  const double top = FlangeOffset(robot) + task.peg.length;  // E to P along the approach axis
  if (task.dimension == 2) {
    // P's axis (y) against E's x, P's z on E's z: a quarter turn about z.
    mount.X_EP =
        Eigen::Translation3d(top, 0, 0) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ());
  } else {
    // P's axis (z) against E's z: a half turn about x.
    mount.X_EP = Eigen::Translation3d(0, 0, top) * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX());
  }
  // Level base where the ready posture puts the peg's origin at the nominal start.
  const Eigen::Isometry3d X_NP = UprightStart(task.dimension, start_height);
  const RigidBodyParams peg = MakePegBody(task.peg, task.dimension);
  const control::RobotModel at_origin =
      MountPeg(robot, Eigen::Isometry3d::Identity(), mount.X_EP, peg);
  control::RobotData data = control::MakeData(at_origin);
  control::CalcForwardKinematics(at_origin, mount.q_seed, data);
  const Eigen::Vector3d p_WP =
      control::CalcLinkPose(at_origin, data, at_origin.tip_frame).translation();
  mount.X_NB = Eigen::Translation3d(X_NP.translation() - p_WP) * Eigen::Isometry3d::Identity();
  // The ready posture must hold the peg upright there (exactly for the built-ins, after a small
  // correction for a URDF's zero posture), or no rollout can start.
  try {
    SolvePegPose(MountPeg(robot, mount.X_NB, mount.X_EP, peg), X_NP, mount.q_seed);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(who + ": its ready posture does not point the flange at the hole " +
                                "(the inverse kinematics of the upright peg does not converge " +
                                "from it)");
  }
  return mount;
}

}  // namespace finemotion::sim
