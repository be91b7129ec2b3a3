<?xml version="1.0"?>
<!--
  redcube arm: a UR5-class six-joint arm with a two-finger parallel gripper.

  Kinematics follow the public UR5 dimensions (DH d1 = 0.089159, a2 = 0.425,
  a3 = 0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m) in the frame layout of the
  classic UR5 description: with every joint at zero the arm stands straight up.
  Limits: +/-2 pi on every joint except the elbow (+/-pi), pi rad/s on every joint,
  efforts 150 N m (base, shoulder, elbow) and 28 N m (wrists), as for the real UR5.
  Masses are the UR5's; inertias are those of the primitive (cylinder/box) shapes
  below, so the file is self-contained: primitives only, no meshes, no package paths.

  Gripper: two prismatic fingers closing along the gripper's x axis; each finger's
  joint value is the distance of its inner pad face from the centre line, so the
  opening is the sum of the two joint values (0 .. 0.085 m). PyBullet ignores
  <mimic>; the plant couples the fingers with a JOINT_GEAR constraint.
  The tcp link sits at the grasp centre, 10 mm above the fingertips; its z axis points
  out of the gripper, its x axis is the closing direction.
-->
<robot name="redcube_arm">
  <material name="arm_grey"><color rgba="0.62 0.64 0.67 1"/></material>
  <material name="joint_dark"><color rgba="0.22 0.24 0.27 1"/></material>
  <material name="gripper_black"><color rgba="0.12 0.12 0.13 1"/></material>
  <material name="pad_grey"><color rgba="0.35 0.35 0.37 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.008325" ixy="0" ixz="0" iyy="0.008325" iyz="0" izz="0.01125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.09"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.09"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="150" velocity="3.141592654"/>
  </joint>

  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.008949" ixy="0" ixz="0" iyy="0.008949" iyz="0" izz="0.00666"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.135"/></geometry>
      <material name="arm_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0.068 0" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.06" length="0.135"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.135"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.570796327 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="150" velocity="3.141592654"/>
  </joint>

  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0 0 0.2125" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.13245" ixy="0" ixz="0" iyy="0.13245" iyz="0" izz="0.012237"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.054" length="0.425"/></geometry>
      <material name="arm_grey"/>
    </visual>
    <visual>
      <origin xyz="0 -0.06 0.425" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.055" length="0.12"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.2125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.054" length="0.425"/></geometry>
    </collision>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="150" velocity="3.141592654"/>
  </joint>

  <link name="forearm_link">
    <inertial>
      <origin xyz="0 0 0.196125" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.030079" ixy="0" ixz="0" iyy="0.030079" iyz="0" izz="0.00182"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.196125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.39225"/></geometry>
      <material name="arm_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.196125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.39225"/></geometry>
    </collision>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.570796327 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="28" velocity="3.141592654"/>
  </joint>

  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 0.093 0" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0015034" ixy="0" ixz="0" iyy="0.0015034" iyz="0" izz="0.0009752"/>
    </inertial>
    <visual>
      <origin xyz="0 0.093 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.093 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="28" velocity="3.141592654"/>
  </joint>

  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 0.09465" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0015034" ixy="0" ixz="0" iyy="0.0009752" iyz="0" izz="0.0015034"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.09465" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
      <material name="arm_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.09465" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="28" velocity="3.141592654"/>
  </joint>

  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0.0673 0" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="0.00008015" ixy="0" ixz="0" iyy="0.0001321" iyz="0" izz="0.00008015"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0673 0" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.03"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.0673 0" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.03"/></geometry>
    </collision>
  </link>

  <joint name="gripper_mount_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="gripper_base"/>
    <origin xyz="0 0.0823 0" rpy="-1.570796327 0 0"/>
  </joint>

  <link name="gripper_base">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.000305" ixy="0" ixz="0" iyy="0.001025" iyz="0" izz="0.00097"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
      <material name="gripper_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.13 0.05 0.04"/></geometry>
      <material name="gripper_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.13 0.05 0.04"/></geometry>
    </collision>
  </link>

  <joint name="finger_left_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="finger_left"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.0425" effort="40" velocity="0.15"/>
  </joint>

  <link name="finger_left">
    <inertial>
      <origin xyz="0.006 0 0.035" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000024167" ixy="0" ixz="0" iyy="0.000021017" iyz="0" izz="0.00000435"/>
    </inertial>
    <visual>
      <origin xyz="0.006 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.012 0.03 0.07"/></geometry>
      <material name="pad_grey"/>
    </visual>
    <collision>
      <origin xyz="0.006 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.012 0.03 0.07"/></geometry>
    </collision>
  </link>

  <joint name="finger_right_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="finger_right"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.0425" effort="40" velocity="0.15"/>
  </joint>

  <link name="finger_right">
    <inertial>
      <origin xyz="-0.006 0 0.035" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000024167" ixy="0" ixz="0" iyy="0.000021017" iyz="0" izz="0.00000435"/>
    </inertial>
    <visual>
      <origin xyz="-0.006 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.012 0.03 0.07"/></geometry>
      <material name="pad_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.006 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.012 0.03 0.07"/></geometry>
    </collision>
  </link>

  <joint name="tcp_joint" type="fixed">
    <parent link="gripper_base"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>

  <link name="tcp">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>
</robot>
