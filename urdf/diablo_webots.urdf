<?xml version="1.0"?>
<!--
  DIABLO as DDTRobot's Webots model (diablo-sim-env, protos/DiabloOriginal.proto)
  weighs it, the model the paper most likely ran: urdf/diablo.urdf with the
  Webots masses, inertias and body centre of mass, lumped onto the serial
  links by the same rules. Every difference and its source: urdf/README.md.
  Units: SI (m, kg, kg m^2, rad, N m, rad/s).
-->
<robot name="diablo_webots">
  <material name="body_white"><color rgba="0.92 0.92 0.90 1"/></material>
  <material name="housing_grey"><color rgba="0.45 0.47 0.50 1"/></material>
  <material name="link_black"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="tyre_black"><color rgba="0.08 0.08 0.08 1"/></material>

  <!-- The head (floating base): Webots' 11.639 kg body and centre of mass, plus its
       four casters (4 x 0.065911 kg) at that centre of mass. -->
  <link name="body">
    <inertial>
      <origin xyz="-0.001 0 0.009267" rpy="0 0 0"/>
      <mass value="11.902644"/>
      <inertia ixx="0.071628" ixy="0" ixz="-0.00097471" iyy="0.16274" iyz="0" izz="0.14673"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.24 0.30 0.14"/></geometry>
      <material name="body_white"/>
    </visual>
    <collision>
      <origin xyz="0.01 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.24 0.30 0.14"/></geometry>
    </collision>
  </link>

  <link name="imu">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="imu_frame" type="fixed">
    <parent link="body"/>
    <child link="imu"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- ===================== left leg ===================== -->
  <link name="left_hip">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="left_hip_frame" type="fixed">
    <parent link="body"/>
    <child link="left_hip"/>
    <origin xyz="0 0.18755 0" rpy="0 0 0"/>
  </joint>

  <!-- Serial link 1 ("thigh", angle q1): hip motor housing + twin of link BC. -->
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00407919" ixy="0" ixz="0" iyy="0.00424021" iyz="0" izz="0.003526972"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.05"/></geometry>
      <material name="housing_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.14"/></geometry>
      <material name="link_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.14"/></geometry>
    </collision>
  </link>
  <joint name="left_hip_joint" type="revolute">
    <parent link="left_hip"/>
    <child link="left_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="2.0" effort="90" velocity="18.8496"/>
  </joint>

  <!-- Serial link 2 ("shank", angle q1 + q2): twins of links OB and DE. -->
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.171103"/>
      <inertia ixx="0.00367046" ixy="0" ixz="0" iyy="0.00367888" iyz="0" izz="0.003368657"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.14"/></geometry>
      <material name="link_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.14"/></geometry>
    </collision>
  </link>
  <joint name="left_knee_joint" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.3" upper="2.7" effort="90" velocity="18.8496"/>
  </joint>

  <link name="left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.9494"/>
      <inertia ixx="0.00693" ixy="0" ixz="0" iyy="0.01257" iyz="0" izz="0.00693"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0935" length="0.052"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.0525 0.012"/></geometry>
      <material name="housing_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0935" length="0.052"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="left_shank"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.0537 -0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="104.7198"/>
  </joint>

  <link name="left_wheel_center">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="left_wheel_center_frame" type="fixed">
    <parent link="left_shank"/>
    <child link="left_wheel_center"/>
    <origin xyz="0 0.0537 -0.14" rpy="0 0 0"/>
  </joint>

  <!-- ===================== right leg ===================== -->
  <link name="right_hip">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="right_hip_frame" type="fixed">
    <parent link="body"/>
    <child link="right_hip"/>
    <origin xyz="0 -0.18755 0" rpy="0 0 0"/>
  </joint>

  <!-- Serial link 1 ("thigh", angle q1): hip motor housing + twin of link BC. -->
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00407919" ixy="0" ixz="0" iyy="0.00424021" iyz="0" izz="0.003526972"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.05"/></geometry>
      <material name="housing_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.14"/></geometry>
      <material name="link_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.14"/></geometry>
    </collision>
  </link>
  <joint name="right_hip_joint" type="revolute">
    <parent link="right_hip"/>
    <child link="right_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="2.0" effort="90" velocity="18.8496"/>
  </joint>

  <!-- Serial link 2 ("shank", angle q1 + q2): twins of links OB and DE. -->
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.171103"/>
      <inertia ixx="0.00367046" ixy="0" ixz="0" iyy="0.00367888" iyz="0" izz="0.003368657"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.14"/></geometry>
      <material name="link_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.14"/></geometry>
    </collision>
  </link>
  <joint name="right_knee_joint" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.3" upper="2.7" effort="90" velocity="18.8496"/>
  </joint>

  <link name="right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.9494"/>
      <inertia ixx="0.00693" ixy="0" ixz="0" iyy="0.01257" iyz="0" izz="0.00693"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0935" length="0.052"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.0525 0.012"/></geometry>
      <material name="housing_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0935" length="0.052"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="right_shank"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.0537 -0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="104.7198"/>
  </joint>

  <link name="right_wheel_center">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="right_wheel_center_frame" type="fixed">
    <parent link="right_shank"/>
    <child link="right_wheel_center"/>
    <origin xyz="0 -0.0537 -0.14" rpy="0 0 0"/>
  </joint>

</robot>
