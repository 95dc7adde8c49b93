#pragma once
// The scene of a task as an MJCF model for MuJoCo (docs/simulator.md, "The MuJoCo engine"):
// what `finemotion export-mjcf` writes and what the MuJoCo engine (sim/mujoco_plant.h) loads.
// Text only: this file needs no MuJoCo headers, so a build without MuJoCo still exports.
//
// Frames: MuJoCo's world is the nominal hole frame N; the hole part is a static body "hole"
// at X_NT, whose geoms are given in the true hole frame T (= H of docs/notation.md); the peg
// is the body "peg" whose frame is P (origin at the centre of the bottom face, axis along
// the peg). MuJoCo collides convex primitives only, so the hole part is a union of boxes
// (MjcfHolePieces says which); the peg is a box or a cylinder of the task's size with the
// mass properties of sim::MakePegBody (the native simulator's body).
//
// Planar tasks become a slab of thickness 2 peg.radius in z with the peg on three joints
// (slide x, slide y, hinge z at P): the motion is exactly planar and the joint coordinates are
// those of control::MakeFreeBody2d. Spatial pegs have a free joint.
//
// With an arm (MjcfOptions::arm, `export-mjcf --robot`) the peg is welded to the arm's last
// link instead: the arm's bodies nest from a static base body at X_NB, each on its hinge or
// slide joint about its joint frame's z (the body frame B of control/robot_model.h), with the
// mass properties of the robot model and a motor per joint taking the joint torque (or force)
// as its control; the keyframe "start" holds the joint coordinates that put the peg at its start
// pose. MuJoCo's joint-space model is then the one control::CalcMassMatrix, CalcBias and
// CalcGravity compute for sim::MountPeg's model (tests/sim/mjcf_arm_test.cc).

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "io/task.h"
#include "sim/arm_mount.h"

namespace finemotion::sim {

struct MjcfOptions {
  // The true hole frame in the nominal one (where the hole part is).
  Eigen::Isometry3d X_NT = Eigen::Isometry3d::Identity();
  // Coulomb coefficient of every contact; unset: the middle of the task's friction range.
  std::optional<double> mu;
  // Gravity in N, m/s^2; unset: 9.81 along -y (planar) or -z (spatial).
  std::optional<Eigen::Vector3d> gravity_N;
  // The peg's start pose in N (the keyframe "start"); unset: upright on the nominal axis with
  // its bottom centre 5 mm above the nominal mouth (sim::RolloutOptions' default).
  std::optional<Eigen::Isometry3d> X_NP_start;
  // Sensor site "wrist" in P: the point and axes the wrist wrench is read at.
  Eigen::Vector3d p_PS = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_PS = Eigen::Matrix3d::Identity();
  // s: MuJoCo's step. 0.2 ms: the contact time constant (below) must be at least two steps.
  double timestep = 2e-4;
  // Boxes in the ring that stands for a round hole (at least 8). Their inner faces form a
  // regular polygon whose inscribed circle is the bore, so the fit is the true one across a
  // face and looser by at most R (1/cos(pi/N) - 1) at its corners: 12 um at R = 10 mm, N = 64.
  int ring_segments = 64;
  // The arm that holds the peg (its joints, inertias and motors; sim::StandardMount gives the
  // mount every command uses); unset: the peg alone on its free (planar: three) joints.
  std::optional<ArmMount> arm;
  // Document the choices in comments of the XML (export-mjcf); the engine's own copy skips
  // them.
  bool comments = true;
};

// The MJCF text. Throws std::invalid_argument for a task the export cannot represent (a
// non-positive size; a hole narrower than the peg is allowed) or bad options (a non-finite pose, a
// timestep outside (0, 0.01] s, fewer than 8 ring segments, a negative mu, an arm that is not a
// joint tree of the task's dimension or cannot reach the start pose).
std::string ExportMjcf(const io::Task& task, const MjcfOptions& options = MjcfOptions());

// The contact parameters the export writes, for documents and tests: the contact time
// constant (s) and damping ratio of solref, and the impedance (dmin, dmax, width in m) of
// solimp.
struct MjcfContactParams {
  double time_constant = 1e-3;  // s, >= 2 timesteps (MuJoCo's refsafe clamps it otherwise)
  double damping_ratio = 1;     // critical: no bounce
  double dmin = 0.99;           // impedance at zero penetration
  double dmax = 0.999;          // impedance from `width` of penetration on
  double width = 1e-4;          // m
  double impratio = 10;         // friction-to-normal impedance ratio (elliptic cone)
  int noslip_iterations = 20;   // post-solve iterations that remove slip (creep)
};
MjcfContactParams MjcfContact();

}  // namespace finemotion::sim
