<?xml version="1.0"?>
<!--
  ABB IRB 2400 (2400/16 and 2400/10 arm), written for weldop from ABB's published
  kinematics: base to axis 2 height 615 mm, axis 2 offset 100 mm, lower arm 705 mm,
  axis 3 to axis 4 offset 135 mm, upper arm 755 mm, axis 5 to flange 85 mm.
  Joint zeros and directions as the ABB controller counts them: at zero the lower arm
  is vertical and the upper arm horizontal; axis 2 positive tilts the arm forward,
  axis 3 positive tilts the upper arm down. Flange frame tool0 is ABB's tool0
  (z out of the flange, x pointing down at all-zero joints).
  Limits from the product specification; velocity in rad/s (150, 150, 150, 360, 360, 450 deg/s).
  Collision geometry: primitives that enclose the real arm (never thinner than it).
-->
<robot name="abb_irb2400">
  <material name="abb_orange"><color rgba="1.0 0.43 0.0 1.0"/></material>
  <material name="abb_grey"><color rgba="0.35 0.35 0.35 1.0"/></material>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.1"/><mass value="80"/><inertia ixx="2" ixy="0" ixz="0" iyy="2" iyz="0" izz="2"/></inertial>
    <visual><origin xyz="-0.05 0 0.1"/><geometry><box size="0.72 0.60 0.20"/></geometry><material name="abb_grey"/></visual>
    <collision><origin xyz="-0.05 0 0.1"/><geometry><box size="0.72 0.60 0.20"/></geometry></collision>
  </link>

  <link name="link_1">
    <inertial><origin xyz="0 0 0.4"/><mass value="60"/><inertia ixx="2" ixy="0" ixz="0" iyy="2" iyz="0" izz="2"/></inertial>
    <visual><origin xyz="0 0 0.36"/><geometry><cylinder radius="0.26" length="0.32"/></geometry><material name="abb_orange"/></visual>
    <visual><origin xyz="0.06 0 0.6"/><geometry><box size="0.42 0.46 0.24"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0.36"/><geometry><cylinder radius="0.26" length="0.32"/></geometry></collision>
    <collision><origin xyz="0.06 0 0.6"/><geometry><box size="0.42 0.46 0.24"/></geometry></collision>
  </link>

  <link name="link_2">
    <inertial><origin xyz="0 0 0.35"/><mass value="30"/><inertia ixx="1.5" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="0.2"/></inertial>
    <visual><origin xyz="0 0 0.3525"/><geometry><box size="0.20 0.26 0.93"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0.3525"/><geometry><box size="0.20 0.26 0.93"/></geometry></collision>
  </link>

  <link name="link_3">
    <inertial><origin xyz="-0.05 0 0.08"/><mass value="25"/><inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial>
    <visual><origin xyz="-0.08 0 0.08"/><geometry><box size="0.46 0.24 0.28"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="-0.08 0 0.08"/><geometry><box size="0.46 0.24 0.28"/></geometry></collision>
  </link>

  <link name="link_4">
    <inertial><origin xyz="0.4 0 0"/><mass value="12"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.6" iyz="0" izz="0.6"/></inertial>
    <visual><origin xyz="0.41 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.10" length="0.57"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.41 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.10" length="0.57"/></geometry></collision>
  </link>

  <link name="link_5">
    <inertial><origin xyz="0 0 0"/><mass value="4"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.15 0.16 0.15"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.15 0.16 0.15"/></geometry></collision>
  </link>

  <link name="link_6">
    <inertial><origin xyz="0.07 0 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual><origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.02"/></geometry><material name="abb_grey"/></visual>
    <collision><origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.02"/></geometry></collision>
  </link>

  <link name="tool0"/>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.6179938779914944" effort="1000"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0.100 0 0.615" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.7453292519943295" upper="1.9198621771937625" velocity="2.6179938779914944" effort="1000"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0 0 0.705" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="1.1344640137963142" velocity="2.6179938779914944" effort="1000"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 0 0.135" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.490658503988659" upper="3.490658503988659" velocity="6.283185307179586" effort="300"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0.755 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" velocity="6.283185307179586" effort="300"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0.085 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-6.981317007977318" upper="6.981317007977318" velocity="7.853981633974483" effort="300"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
