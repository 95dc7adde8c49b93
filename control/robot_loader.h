#pragma once
// Robot models from names and files (docs/control.md "Robot files"):
//   - built-ins by name: free (spatial free body), free2d (planar free body), planar3r,
//     puma560, arm7 (the DH ones are the files in data/robots/, compiled in);
//   - DH robot files (YAML, `finemotion_robot: 1`, standard or modified DH);
//   - URDF files (urdfdom): revolute, continuous, prismatic and fixed joints in a tree.
// Every error is an io::InputError naming the file, line (YAML) or element (URDF) and rule.

#include <span>
#include <string>
#include <string_view>

#include "control/robot_model.h"

namespace finemotion::control {

// The names LoadRobot takes as built-ins.
std::span<const std::string_view> BuiltInRobotNames();

// A built-in name, or a path: "*.urdf" is read as URDF, anything else as a DH robot file.
RobotModel LoadRobot(std::string_view name_or_path);

RobotModel ParseDhRobot(std::string_view yaml_text, const std::string& source_name);
RobotModel LoadDhRobotFile(const std::string& path);

RobotModel ParseUrdf(const std::string& xml_text, const std::string& source_name);
RobotModel LoadUrdfFile(const std::string& path);

// The default mass properties of the built-in free bodies: a 1 kg solid cube of 0.1 m side
// (I = m a² / 6 about each axis), the body frame at its centre. A simulator builds its free
// body from the task's peg instead; this one is for checking the command and the algorithms.
MassProperties DefaultFreeBodyMass();

}  // namespace finemotion::control
