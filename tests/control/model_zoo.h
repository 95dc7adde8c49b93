#pragma once
// Test support: every kind of model the property tests run on, with a name for messages.

#include <string>
#include <utility>
#include <vector>

#include "control/robot_loader.h"
#include "control/robot_model.h"

namespace finemotion::test_support {

// A URDF tree with what a real file holds: a branch, a prismatic joint, axes off z, rotated
// joint origins, a fixed link with mass merged into its parent, inertias with rotated axes.
inline constexpr const char* kBranchyUrdf = R"(<?xml version="1.0"?>
<robot name="branchy">
  <link name="root"/>
  <joint name="j1" type="revolute">
    <parent link="root"/><child link="l1"/>
    <origin xyz="0.1 0 0.2" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.05 0.01 0.1" rpy="0.3 0 0.1"/><mass value="2"/>
      <inertia ixx="0.03" ixy="0.001" ixz="0" iyy="0.025" iyz="0.002" izz="0.01"/></inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0.1 0.3" rpy="0 0.4 0"/><axis xyz="1 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.02 0 0.05" rpy="0 0 0"/><mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.008"/></inertial>
  </link>
  <joint name="j3" type="continuous">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0 0" rpy="-0.5 0 0.2"/><axis xyz="0 1 0"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.1 0.02 0" rpy="0 0.2 0"/><mass value="0.8"/>
      <inertia ixx="0.004" ixy="0" ixz="0.0005" iyy="0.006" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="j3_tool" type="fixed">
    <parent link="l3"/><child link="l3_tool"/>
    <origin xyz="0.15 0 0.02" rpy="0 0 1"/>
  </joint>
  <link name="l3_tool">
    <inertial><origin xyz="0.01 0 0" rpy="0 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/></inertial>
  </link>
  <joint name="j4" type="revolute">
    <parent link="l1"/><child link="l4"/>
    <origin xyz="0 -0.1 0.25" rpy="0.7 0 0"/><axis xyz="0.3 -0.2 0.9"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <link name="l4">
    <inertial><origin xyz="0 0.04 0.06" rpy="0 0 0"/><mass value="0.9"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.002"/></inertial>
  </link>
</robot>
)";

// Standard DH with a prismatic joint and offsets: the other DH path.
inline constexpr const char* kStandardDhYaml = R"(finemotion_robot: 1
name: scara_like
convention: standard
links:
  - {name: l1, joint: revolute, a: 0.35 m, alpha: 0 deg, d: 0.4 m, theta: 10 deg, mass: 3 kg,
     com: [-0.15, 0, 0.02], inertia: {xx: 0.01, yy: 0.04, zz: 0.04, xy: 0.001}}
  - {name: l2, joint: revolute, a: 0.25 m, alpha: 180 deg, d: 0, mass: 2 kg,
     com: [-0.1, 0.01, 0], inertia: {xx: 0.005, yy: 0.02, zz: 0.02}}
  - {name: l3, joint: prismatic, a: 0, alpha: 0, d: 0.1 m, theta: 0, mass: 0.7 kg,
     com: [0, 0, -0.1], inertia: {xx: 0.003, yy: 0.003, zz: 0.0004}}
  - {name: l4, joint: revolute, a: 0.02 m, alpha: 30 deg, d: 0.05 m, mass: 0.3 kg,
     com: [0.01, 0, 0.01], inertia: {xx: 0.0002, yy: 0.0002, zz: 0.0001}}
)";

struct NamedModel {
  std::string name;
  control::RobotModel model;
};

inline std::vector<NamedModel> AllModels() {
  std::vector<NamedModel> models;
  for (const char* name : {"free", "free2d", "planar3r", "puma560", "arm7"}) {
    models.push_back({name, control::LoadRobot(name)});
  }
  models.push_back(
      {"two_link_planar.urdf",
       control::LoadUrdfFile(FINEMOTION_SOURCE_DIR "/data/robots/two_link_planar.urdf")});
  models.push_back({"branchy.urdf", control::ParseUrdf(kBranchyUrdf, "branchy.urdf")});
  models.push_back({"scara_like.yaml", control::ParseDhRobot(kStandardDhYaml, "scara_like.yaml")});
  return models;
}

}  // namespace finemotion::test_support
