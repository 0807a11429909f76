<?xml version="1.0"?>
<!--
  The two-link flexible-joint arm of section 4 of "Adaptive dynamic surface
  control of a flexible-joint robot with parametric uncertainties".

  Link data are the paper's, in each link's frame:
    m1 = 6.07 kg, p_c1 = (0.169, 0, 0.0026) m, I_c1 = [[0.0074, 0, -0.002], [0, 0.0718, 0], [-0.002, 0, 0.0742]] kg.m^2
    m2 = 5.76 kg, p_c2 = (0.162, 0, 0) m,      I_c2 = diag(0.0065, 0.0654, 0.0685) kg.m^2
    p_01 = (0, 0, 0.055) m, p_12 = (0.3, 0, 0.06) m
  Both joints rotate about z. Gravity (0, -9.8, 0) m/s^2 is set by the
  experiment config, so the arm moves in the vertical x-y plane.
  Joint stiffness K and motor inertia J are not URDF data: they come from the
  experiment config (the paper: K = 100 N.m/rad, J = 0.0197 kg.m^2).
  The paper gives no joint limits; the limits below are wide placeholders
  that fjdsc does not enforce.
  The visual geometry is a simple drawing for viewers and has no mass.
-->
<robot name="two_link_fj">
  <material name="base_grey"><color rgba="0.35 0.35 0.38 1.0"/></material>
  <material name="link1_blue"><color rgba="0.15 0.45 0.80 1.0"/></material>
  <material name="link2_orange"><color rgba="0.95 0.55 0.15 1.0"/></material>
  <material name="joint_dark"><color rgba="0.10 0.10 0.10 1.0"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.055"/></geometry>
      <material name="base_grey"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="10000" velocity="100"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.169 0 0.0026" rpy="0 0 0"/>
      <mass value="6.07"/>
      <inertia ixx="0.0074" ixy="0" ixz="-0.002" iyy="0.0718" iyz="0" izz="0.0742"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0.15 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.3 0.05 0.03"/></geometry>
      <material name="link1_blue"/>
    </visual>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.3 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="10000" velocity="100"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.162 0 0" rpy="0 0 0"/>
      <mass value="5.76"/>
      <inertia ixx="0.0065" ixy="0" ixz="0" iyy="0.0654" iyz="0" izz="0.0685"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.07"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.045 0.025"/></geometry>
      <material name="link2_orange"/>
    </visual>
  </link>

  <joint name="tip_joint" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip">
    <visual>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
</robot>
