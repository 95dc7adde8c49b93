#pragma once
// The arm a task names (`robot:` in the task file), on the standard mount (sim/arm_mount.h):
// loaded from its built-in table or URDF file and placed where every command places it.

#include <optional>
#include <string>
#include <vector>

#include "io/task.h"
#include "sim/arm_mount.h"

namespace finemotion::cli {

// The standard mount of the task's robot; nullopt for `free` (the peg alone). A URDF the
// loader refuses, or an arm the mount cannot use (a ready posture that does not point the
// flange at the hole), is an io::InputError naming task_path's `robot`.
std::optional<sim::ArmMount> TaskArm(const io::Task& task, const std::string& task_path);

// What `plan` says when the task's robot is an arm: the planner's model is the peg as a free
// object, and the arm's apparent inertia at the peg (sim/apparent_inertia.h) says how far that
// is from the arm, along the insertion axis and about the tilt axes. An arm that `simulate`
// would refuse (TaskArm's error) is said as a warning too: planning does not need the arm.
// Empty for `free`.
std::vector<std::string> ArmWarnings(const io::Task& task, const std::string& task_path);

// How reports name the task's robot: the built-in's name, or the URDF file's path.
std::string RobotName(const io::Task& task);

}  // namespace finemotion::cli
