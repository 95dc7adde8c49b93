<?xml version="1.0"?>
<!-- A planar two-link arm in the x-y plane (joints about z), written by hand for the
     textbook check (tests/control/urdf_loader_test.cc, tests/cli/robot_cli_test.cc):
     link lengths l1 = 1 m, l2 = 0.8 m; each link a point-like mass at its far end
     (m1 = 2 kg, m2 = 1.5 kg) plus a small rotational inertia about its centre of mass
     (I1 = 0.05, I2 = 0.02 kg m^2 about z), so that
       A11 = I1 + I2 + m1 l1^2 + m2 (l1^2 + l2^2 + 2 l1 l2 cos q2)
       A12 = I2 + m2 (l2^2 + l1 l2 cos q2),  A22 = I2 + m2 l2^2
     and with gravity g along -y
       g1 = (m1 + m2) g l1 cos q1 + m2 g l2 cos(q1 + q2),  g2 = m2 g l2 cos(q1 + q2). -->
<robot name="two_link_planar">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="5"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.8 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="forearm"/>
    <child link="tip"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
