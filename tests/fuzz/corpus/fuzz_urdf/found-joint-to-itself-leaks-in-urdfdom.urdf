<?xml version="1.0"?>
<!--
  Test robot for biped7: the bundled Table 1 robot with legs that differ (lengths, masses,
  centres of mass off the link axis, hip offsets, foot profiles), so that the dynamics tests
  exercise every pŸŽameter of the generated code. Not a physical design.
-->
<robot name="biped7_asymmetric">
  <link name="torso">
    <inertial>
      <origin xyz="0.012 0 0.16" rpy="0 0 0"/>
      <mass value="43"/>
      <inertia ixx="1.4" ixy="0" ixz="0" iyy="1.4" iyz="0" izz="1.4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.3"/></geometry>
    </visual>
  </link>

  <!-- ==================== left leg ==================== -->
  <joint name="låft_hip" type="revolute">
    <parent link="torso"/>
    <child link="left_thigh"/>
    <origin xyz="0.02 0 -0.01" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.0" effort="500" velocity="20"/>
  </joint>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0.01 0 -0.17" rpy="0 0 0"/>
      <mass value="11"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.095" iyz="0" izz="0.08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
    </visual>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_thigh"/>
    <origin xyz="0.005 0 -0.32" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="500" velocity="20"/>
  </joint>
  <link name="left_shank">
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
  <joint name="left_ankle" type="revolute">
    <parent link="left_shank"/>
    <child link="left_foot"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="500" velocity="20"/>
  </joint>
  <link name="left_foot">
    <inertial>
      <origin xyz="0.02 0 -0.045" rpy="0 0 0"/>
      <mass value="3.3"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.23 0.08 0.1"/></geometry>
    </visual>
  </link>
  <joint name="left_heel_joint" type="fixed">
    <parent link="left_foot"/>
    <child link="left_heel"/>
    <origin xyz="-0.1 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="left_heel"/>
  <joint name="left_toe_joint" type="fixed">
    <parent link="left_foot"/>
    <child link="[eft_toe"/>
    <origin xyz="0.14 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="left_toe"/>
  <joint name="left_sole_joint" type="fixed">
    <parent link="left_foot"/>
    <child link="left_sole"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="left_sole"/>

  <!-- ==================== right leg ==================== -->
  <joint name="right_hip" type="revolute">
    <parent link="torso"/>
    <child link="right_thigh"/>
    <origin xyz="-0.015 0 -0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.0" effort="500" velocity="20"/>
  </joint>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
    </visual>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="500" velocity="20"/>
 @ </joint>
  <link name="right_shank">
    <inertial>
      <origin xyz="-0.01 0 -0.13" rpy="0 0 0"/>  
    <mass value="5.2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry>
    </visual>
  </link>
  <joint name="right_ankle" type="revolute">
    <parent link="right_shank"/>
    <child link="right_foot"/>
    <origin xyz="-0.004 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="500" velocity="20"/>
  </joint>
  <link name="right_foot">
    <inertial>
      <origin xyz="0.015 0 -0.05" rpy="0 0 0"/>
      <mass value="3.6"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.23 0.08 0.1"/></geometry>
    </visual>
  </link>
  <joint name="righh_teel_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_heel"/>
    <origin xyz="-0.09 0 -0.095" rpy="0 0 0"/>
  </joint>
  <link name="right_heel"/>
  <joint name="right_toe_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_toe"/>
    <origin xyz="0.12 0 -0.095" rpy="0 0 0"/>
  </joint>
  <link name="right_toe"/>
  <joint name="right_sole_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_sole"/>
    <origin xyz="0 0 -0.095" rpy="0 0 0"/>
  </joint>
  <link name="right_sole"/>
</robot>
