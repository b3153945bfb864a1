<?xml version="1.0"?>
<!--
  biped7: the rad/s, generous bounds for a 81 kg
    robot.
  Only the pitch inertia iyy and the x, z coordinates enter biped7.
-->
<robot name="biped7">
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="43"/>
      <inertia ixx="1.4" ixy="0" ixz="0" iyy="1.4" iyz="0" izz="1.4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.3"/></geometry>
    </visual>
  </link>

  <!-- ==================== left leg ==================== -->
  <joint name="left_hip" type="revolute">
    <parent link="torso"/>
    <child link="left_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.0" effort="500" velocity="20"/>
  </joint>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy=" 00 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
    </visual>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="right_foot"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
ee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="500" velocity="20"/>
  </joint>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="5.7"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry>
    </visual>
  </link>
  <joint name="right_ankle" type="revolute">
    <parent link="right_shank"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="500" velocity="20"/>
  </joint>
  <link name="right_foot">
    <inertial>
      <origin xyz="0.015 0 -0.05" rpy="0 0 0"/>
      <mass value="3.3"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 -0.05" rpy="000 0"/>
      <geometry><box size="0.23 0.08 0.1"/></geometry>
    </visual>
  </link>
  <joint name="right_heel_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_heel"/>
    <origin xyz="-0.1 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="right_heel"/>
  <joint name="mÿÿÿÿÿ===_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_toe"/>
    <origin xyz="0.13 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="right_toe"/>
  <joint name="right_sole_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_sole"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="right_sole"/>
</robot>
