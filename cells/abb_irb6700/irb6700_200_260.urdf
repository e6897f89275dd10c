<?xml version="1.0"?>
<!--
  ABB IRB 6700-200/2.60 (the spot-welding size of the IRB 6700 family), written for weldop
  from ABB's published kinematics: base to axis 2 height 780 mm, axis 2 offset 320 mm,
  lower arm 1125 mm, axis 3 to axis 4 offset 200 mm, upper arm (axis 3 to the wrist
  centre) 1142.5 mm, axis 5 to flange 200 mm.
  Joint zeros and directions as the ABB controller counts them: at zero the lower arm
  is vertical and the upper arm horizontal; axis 2 positive tilts the arm forward,
  axis 3 positive tilts the upper arm down. Flange frame tool0 is ABB's tool0
  (z out of the flange, x pointing down at all-zero joints).
  Axis ranges from the product specification (+-170, -65/+85, -180/+70, +-300, +-130,
  +-360 deg); velocity in rad/s (110, 110, 110, 190, 150, 210 deg/s).
  Collision geometry: primitives that enclose the real arm (never thinner than it).
-->
<robot name="abb_irb6700_200_260">
  <material name="abb_orange"><color rgba="1.0 0.43 0.0 1.0"/></material>
  <material name="abb_grey"><color rgba="0.35 0.35 0.35 1.0"/></material>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.15"/><mass value="400"/><inertia ixx="30" ixy="0" ixz="0" iyy="30" iyz="0" izz="30"/></inertial>
    <visual><origin xyz="-0.05 0 0.15"/><geometry><box size="1.10 0.95 0.30"/></geometry><material name="abb_grey"/></visual>
    <collision><origin xyz="-0.05 0 0.15"/><geometry><box size="1.10 0.95 0.30"/></geometry></collision>
  </link>

  <link name="link_1">
    <inertial><origin xyz="0 0 0.5"/><mass value="300"/><inertia ixx="20" ixy="0" ixz="0" iyy="20" iyz="0" izz="20"/></inertial>
    <visual><origin xyz="0 0 0.46"/><geometry><cylinder radius="0.48" length="0.32"/></geometry><material name="abb_orange"/></visual>
    <visual><origin xyz="0.12 0 0.78"/><geometry><box size="0.78 0.86 0.36"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0.46"/><geometry><cylinder radius="0.48" length="0.32"/></geometry></collision>
    <collision><origin xyz="0.12 0 0.78"/><geometry><box size="0.78 0.86 0.36"/></geometry></collision>
  </link>

  <link name="link_2">
    <inertial><origin xyz="0 0 0.55"/><mass value="150"/><inertia ixx="16" ixy="0" ixz="0" iyy="16" iyz="0" izz="2"/></inertial>
    <visual><origin xyz="0 0 0.5625"/><geometry><box size="0.32 0.44 1.43"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0 0 0.5625"/><geometry><box size="0.32 0.44 1.43"/></geometry></collision>
  </link>

  <link name="link_3">
    <inertial><origin xyz="-0.1 0 0.15"/><mass value="120"/><inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="5"/></inertial>
    <visual><origin xyz="-0.10 0 0.18"/><geometry><box size="0.80 0.44 0.50"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="-0.10 0 0.18"/><geometry><box size="0.80 0.44 0.50"/></geometry></collision>
  </link>

  <link name="link_4">
    <inertial><origin xyz="0.55 0 0"/><mass value="60"/><inertia ixx="1" ixy="0" ixz="0" iyy="7" iyz="0" izz="7"/></inertial>
    <visual><origin xyz="0.58 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.17" length="0.92"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.58 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.17" length="0.92"/></geometry></collision>
  </link>

  <link name="link_5">
    <inertial><origin xyz="0 0 0"/><mass value="25"/><inertia ixx="0.4" ixy="0" ixz="0" iyy="0.4" iyz="0" izz="0.4"/></inertial>
    <visual><origin xyz="0.02 0 0"/><geometry><box size="0.30 0.34 0.30"/></geometry><material name="abb_orange"/></visual>
    <collision><origin xyz="0.02 0 0"/><geometry><box size="0.30 0.34 0.30"/></geometry></collision>
  </link>

  <link name="link_6">
    <inertial><origin xyz="0.02 0 0"/><mass value="3"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><origin xyz="-0.02 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.125" length="0.04"/></geometry><material name="abb_grey"/></visual>
    <collision><origin xyz="-0.02 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.125" length="0.04"/></geometry></collision>
  </link>

  <link name="tool0"/>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1.9198621771937625" effort="10000"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0.320 0 0.780" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.1344640137963142" upper="1.4835298641951802" velocity="1.9198621771937625" effort="10000"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0 0 1.125" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="1.2217304763960306" velocity="1.9198621771937625" effort="10000"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 0 0.200" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-5.235987755982989" upper="5.235987755982989" velocity="3.3161255787892263" effort="3000"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="1.1425 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.2689280275926285" upper="2.2689280275926285" velocity="2.6179938779914944" effort="3000"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0.200 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.6651914291880923" effort="3000"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
