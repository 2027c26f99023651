<?xml version="1.0"?>
<!-- Stanford (Scheinman) arm R R P R R R, Corke's mdl_stanford; see examples/README.md -->
<robot name="stanford_arm">
  <link name="base_link">
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1" effort="100"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.1105 0.3945" rpy="-1.5707963267948966 0 0"/>
      <mass value="9.29"/>
      <inertia ixx="0.276" ixy="0" ixz="0" iyy="0.255" iyz="0" izz="0.071"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.412" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1" effort="100"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 -0.9" rpy="1.5707963267948966 0 0"/>
      <mass value="5.01"/>
      <inertia ixx="0.108" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="joint3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.154" rpy="1.5707963267948966 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.3048" upper="1.27" velocity="0.5" effort="200"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 -6.447" rpy="0 0 0"/>
      <mass value="4.25"/>
      <inertia ixx="2.51" ixy="0" ixz="0" iyy="2.51" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="2" effort="20"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 -0.054 -0.092" rpy="-1.5707963267948966 0 0"/>
      <mass value="1.08"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" velocity="2" effort="20"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 -0.566 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0.63"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="2" effort="20"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 1.817" rpy="0 0 0"/>
      <mass value="0.51"/>
      <inertia ixx="0.013" ixy="0" ixz="0" iyy="0.013" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.263" rpy="0 0 0"/>
  </joint>
  <link name="flange">
  </link>
</robot>
