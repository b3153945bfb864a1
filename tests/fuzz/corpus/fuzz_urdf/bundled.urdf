<?xml version="1.0"?>
<!--
  biped7: the planar seven-link biped of Bagheri & Musavi (2007), Table 1.

  Frames (docs/conventions.md): root link `torso`, its frame at the hip joint centre, z along the
  torso. Every joint is revolute about +y; a positive angle leans a link's z axis forward.
  The legs hang along -z; both hips sit at the torso origin (the model is sagittal: y = 0).

  From Table 1: link lengths 0.3 m (torso, thigh, shank); masses torso 43, thigh 10, shank 5.7,
  foot 3.3 kg (total 81 kg); pitch inertias about the centre of mass torso 1.4, thigh 0.08,
  shank 0.02, foot 0.01 kg m^2; foot profile l_an 0.1 (ankle height), l_ab 0.1 (ankle to heel),
  l_af 0.13 m (ankle to toe).

  Assumptions (not in Table 1; see README "The model"):
  - Torso, thigh and shank centres of mass at mid-link, on the link axis (0.15 m from the
    proximal joint): the chapter draws uniform links and gives no offsets.
  - Foot centre of mass at the centre of the foot's profile box: x = (l_af - l_ab)/2 = 0.015 m
    forward of the ankle, z = -l_an/2 = -0.05 m.
  - ixx and izz, which the planar model never uses, equal iyy.
  - Joint limits: hip [-1.6, 1.0] rad (positive swings the leg backward), knee [0, 2.6] rad
    (positive bends the knee forward of the shank, the human knee's only direction), ankle
    [-1.2, 1.2] rad (an assumption: the chapter gives no range, and Table 1's own gait reaches
    -0.975 rad at toe-off); effort 500 N m and velocity 20 rad/s, generous bounds for a 81 kg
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
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
    </visual>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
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
    <limit lower="-1.2" upper="1.2" effort="500" velocity="20"/>
  </joint>
  <link name="left_foot">
    <inertial>
      <origin xyz="0.015 0 -0.05" rpy="0 0 0"/>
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
    <child link="left_toe"/>
    <origin xyz="0.13 0 -0.1" rpy="0 0 0"/>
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
    <origin xyz="0 0 0" rpy="0 0 0"/>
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
      <origin xyz="0.015 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.23 0.08 0.1"/></geometry>
    </visual>
  </link>
  <joint name="right_heel_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_heel"/>
    <origin xyz="-0.1 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="right_heel"/>
  <joint name="right_toe_joint" type="fixed">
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
