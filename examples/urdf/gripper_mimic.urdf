<?xml version="1.0"?>
<!-- 3-DOF arm with a mimic-driven gripper; see examples/README.md -->
<robot name="gripper_arm">
  <link name="base_link">
  </link>
  <joint name="base_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="turret"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2" effort="20"/>
  </joint>
  <link name="turret">
    <!-- aluminium block 80 x 80 x 100 mm -->
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.728"/>
      <inertia ixx="0.0023616" ixy="0" ixz="0" iyy="0.0023616" iyz="0" izz="0.0018432"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="turret"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="2" effort="40"/>
  </joint>
  <link name="upper_arm">
    <!-- aluminium bar 300 x 50 x 50 mm -->
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="2.025"/>
      <inertia ixx="0.00084375" ixy="0" ixz="0" iyy="0.015609375" iyz="0" izz="0.015609375"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" velocity="2.5" effort="20"/>
  </joint>
  <link name="forearm">
    <!-- aluminium bar 250 x 40 x 40 mm -->
    <inertial>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <mass value="1.08"/>
      <inertia ixx="0.000288" ixy="0" ixz="0" iyy="0.005769" iyz="0" izz="0.005769"/>
    </inertial>
  </link>
  <joint name="palm_joint" type="fixed">
    <parent link="forearm"/>
    <child link="palm"/>
    <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="palm">
    <!-- aluminium block 80 x 60 x 30 mm -->
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.3888"/>
      <inertia ixx="0.0001458" ixy="0" ixz="0" iyy="0.00023652" iyz="0" izz="0.000324"/>
    </inertial>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="palm"/>
    <child link="finger_left"/>
    <origin xyz="0 0.005 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" velocity="0.1" effort="20"/>
  </joint>
  <link name="finger_left">
    <!-- aluminium plate 10 x 20 x 50 mm -->
    <inertial>
      <origin xyz="0 0.01 0.025" rpy="0 0 0"/>
      <mass value="0.027"/>
      <inertia ixx="6.525e-06" ixy="0" ixz="0" iyy="5.85e-06" iyz="0" izz="1.125e-06"/>
    </inertial>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="palm"/>
    <child link="finger_right"/>
    <origin xyz="0 -0.005 0.03" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.03" velocity="0.1" effort="20"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="finger_right">
    <!-- aluminium plate 10 x 20 x 50 mm -->
    <inertial>
      <origin xyz="0 -0.01 0.025" rpy="0 0 0"/>
      <mass value="0.027"/>
      <inertia ixx="6.525e-06" ixy="0" ixz="0" iyy="5.85e-06" iyz="0" izz="1.125e-06"/>
    </inertial>
  </link>
  <joint name="thumb_proximal_joint" type="revolute">
    <parent link="palm"/>
    <child link="thumb_proximal"/>
    <origin xyz="0.035 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.1" upper="0.4" velocity="1" effort="2"/>
    <mimic joint="finger_left_joint" multiplier="10" offset="0.1"/>
  </joint>
  <link name="thumb_proximal">
    <!-- aluminium rod 10 x 10 x 30 mm -->
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.0081"/>
      <inertia ixx="6.75e-07" ixy="0" ixz="0" iyy="6.75e-07" iyz="0" izz="1.35e-07"/>
    </inertial>
  </link>
  <joint name="thumb_distal_joint" type="revolute">
    <parent link="thumb_proximal"/>
    <child link="thumb_distal"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.2" velocity="1" effort="1"/>
    <mimic joint="thumb_proximal_joint" multiplier="0.5" offset="-0.02"/>
  </joint>
  <link name="thumb_distal">
    <!-- aluminium rod 10 x 10 x 20 mm -->
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.0054"/>
      <inertia ixx="2.25e-07" ixy="0" ixz="0" iyy="2.25e-07" iyz="0" izz="9e-08"/>
    </inertial>
  </link>
</robot>
