<?xml version="1.0"?>
<!--
  omniquad: Mulinex-like wheeled quadruped (2-DoF legs + mecanum wheel feet).

  Frames: base_link is the root, z up, x forward, y left.
  Leg prefixes: LF = left front (+x,+y), LH = left hind (-x,+y),
                RF = right front (+x,-y), RH = right hind (-x,-y).
  HFE joints at (+-0.235, +-0.15, 0); upper and lower legs 0.2 m, straight
  down at q = 0; wheel joints 0.038 m laterally outward at the lower-leg end
  (wheel centres at y = +-0.188), wheel radius 0.05 m.
  Left wheel joints rotate about -y ("0 -1 0", mirrored like the real
  Mulinex), right wheel joints about +y ("0 1 0").

  xacro args:
    feet := mecanum (default) | point   (point: fixed sphere foot instead of the wheel)

  The leg macro comes from the package mulinex_description
  (robots/omniquad/urdf/mulinex_description in this repository).
-->
<robot name="omniquad" xmlns:xacro="http://www.ros.org/wiki/xacro">

  <xacro:arg name="feet" default="mecanum"/>

  <xacro:include filename="$(find mulinex_description)/urdf/leg.xacro"/>

  <!-- ============================ properties ============================ -->
  <xacro:property name="base_length" value="0.5"/>
  <xacro:property name="base_width" value="0.3"/>
  <xacro:property name="base_height" value="0.1"/>
  <xacro:property name="base_mass" value="8.0"/>

  <xacro:property name="hip_x" value="0.235"/>
  <xacro:property name="hip_y" value="0.15"/>
  <xacro:property name="hip_z" value="0.0"/>

  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>

  <!-- ============================ base ============================ -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="${base_length} ${base_width} ${base_height}"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="${base_length} ${base_width} ${base_height}"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="${base_mass}"/>
      <xacro:box_inertia m="${base_mass}" x="${base_length}" y="${base_width}" z="${base_height}"/>
    </inertial>
  </link>

  <!-- ============================ legs ============================ -->
  <xacro:mulinex_leg prefix="LF" parent="base_link" x_reflect="1"  y_reflect="1"  wheel_axis_sign="-1"
                     hip_x="${hip_x}" hip_y="${hip_y}" hip_z="${hip_z}" feet="$(arg feet)"/>
  <xacro:mulinex_leg prefix="LH" parent="base_link" x_reflect="-1" y_reflect="1"  wheel_axis_sign="-1"
                     hip_x="${hip_x}" hip_y="${hip_y}" hip_z="${hip_z}" feet="$(arg feet)"/>
  <xacro:mulinex_leg prefix="RF" parent="base_link" x_reflect="1"  y_reflect="-1" wheel_axis_sign="1"
                     hip_x="${hip_x}" hip_y="${hip_y}" hip_z="${hip_z}" feet="$(arg feet)"/>
  <xacro:mulinex_leg prefix="RH" parent="base_link" x_reflect="-1" y_reflect="-1" wheel_axis_sign="1"
                     hip_x="${hip_x}" hip_y="${hip_y}" hip_z="${hip_z}" feet="$(arg feet)"/>

  <!-- A root without inertia: KDL (robot_state_publisher) ignores a root link's inertia. -->
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>
</robot>
