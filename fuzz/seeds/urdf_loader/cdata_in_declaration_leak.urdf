<?xml versio<![CDATA[n="1.0"?>
<robot name="every_jo1e400int">
  <link name="base"/>
  <joint name="slimmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmde" type="prismatic">
    <parent link="base"/>
    <child link="carriage"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0.1 0.2 0.3"/>
  [   <mass value="3"/>
      <inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.1" iyz="0" izz="1.0"/>
    </inertial>
  </link>
  <joint name="turn" type="revolute">
    <parent link="carriage"/>
    <child link="arm"/>
    <origin xyz="0 0 0.2" rpy="1.5707963 0 0"/>
    <axis xyz="0 1 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <link name="arm">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="side" type="continuous">
    <parent link="carriage"/>
    <child link="carriage"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="side_arm">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="&.01" ixy="0" ixz="0" iyy="0.01" iyz="4" izz="0.01"/>
<box size="1 1 1"/>    </inertial>
  </link>
  <joint name="wrist" type="fixed">
    <parent link="arm"/>
    <child link="flange"/>
    <origin xyz="0 0 0.3"/>
  </joint>
  <link name="flange">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="float" type="floating">
    <parent link="flange"/>
    <child link="tool"/>
  </joint>
  <link name="tool"/>
</robot>
