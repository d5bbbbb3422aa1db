<?xml version="1.0"?>
<robot name="xacro_in_urdf" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- a vendor-style base: wheel joints rotated by rpy="-1.5707963267948966 0 0" (-pi/2 written out) -->
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial><mass value="0.8"/><inertia ixx="2e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0"
      izz="2e-3"/></inertial>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_left_link"/>
    <origin xyz="0.0 0.08 0.023" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_left_link">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder length="0.018" radius="${wheel_radius}"/></geometry></collision>
    <inertial><mass value="0.028"/><inertia ixx="1.1e-5" ixy="0" ixz="0" iyy="1.1e-5"
      iyz="0" izz="2.1e-5"/></inertial>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_right_link"/>
    <origin xyz="0.0 -0.08 0.023" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_right_link">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder length="0.018" radius="${wheel_radius}"/></geometry></collision>
    <inertial><mass value="0.028"/><inertia ixx="1.1e-5" ixy="0" ixz="0" iyy="1.1e-5"
      iyz="0" izz="2.1e-5"/></inertial>
  </link>
</robot>
