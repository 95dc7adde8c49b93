#pragma once
// What `finemotion simulate` shows of a rollout (sim/rollout.h): a JSON document
// (format finemotion.simulate/1; keys per docs/simulator.md), a text summary for people, the
// trace as CSV and a figure (SVG): the peg's outline at intervals over the true hole, and the
// contact force and moment over time.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "control/plan.h"
#include "io/task.h"
#include "sim/rollout.h"

namespace finemotion::sim {

// Everything a report names besides the result.
struct RolloutReport {
  std::string task_source;
  std::string plan_source;
  std::string engine = "native";
  std::string robot = "free";  // what holds the peg: the task's robot (a name or a URDF path)
  std::vector<double> offset;  // as typed: 3 (2D) or 6 (3D) values, SI
  Eigen::Isometry3d X_NT = Eigen::Isometry3d::Identity();  // the same offset as a pose
  std::uint64_t seed = 1;
  double mu = 0;
  // The controller's model error (RolloutOptions::estimate_*): 1 and 0 for the exact model.
  double estimate_mass_scale = 1;
  Eigen::Vector3d estimate_com_offset = Eigen::Vector3d::Zero();  // m, in P
  int dimension = 2;
  RolloutResult result;
};

std::string RolloutJson(const RolloutReport& report, const control::Plan& plan);
std::string RolloutText(const RolloutReport& report, const control::Plan& plan);
// One row per control step: time, pose, twist, O, commanded, contact and sensed wrenches at O,
// phase, contact state. Demands a recorded trace.
std::string RolloutTraceCsv(const RolloutReport& report, const control::Plan& plan);
// Demands a recorded trace.
std::string RolloutSvg(const RolloutReport& report, const io::Task& task);

}  // namespace finemotion::sim
