<?xml version="1.0"?>
<!--
  skidsteer: differential / skid-steer platform with two wheels per side.

  Frames: base_link is the root, z up, x forward, y left.
  All wheel joints rotate about +y ("0 1 0"); wheel radius 0.05 m.
  Wheel centres at (+-0.235, +-0.175, -0.04) in base_link.
-->
<robot name="skidsteer" xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- ============================ properties ============================ -->
  <xacro:property name="base_length" value="0.6"/>
  <xacro:property name="base_width" value="0.3"/>
  <xacro:property name="base_height" value="0.12"/>
  <xacro:property name="base_mass" value="10.0"/>

  <xacro:property name="wheel_x" value="0.235"/>
  <xacro:property name="wheel_y" value="0.175"/>
  <xacro:property name="wheel_z" value="-0.04"/>
  <xacro:property name="wheel_radius" value="0.05"/>
  <xacro:property name="wheel_width" value="0.04"/>
  <xacro:property name="wheel_mass" value="0.5"/>
  <xacro:property name="wheel_effort" value="10.0"/>
  <xacro:property name="wheel_velocity" value="30.0"/>

  <!-- ============================ materials ============================ -->
  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1.0"/></material>

  <!-- ========================= inertia helpers ========================= -->
  <xacro:macro name="box_inertia" params="m x y z">
    <inertia ixx="${m*(y*y + z*z)/12.0}" ixy="0.0" ixz="0.0"
             iyy="${m*(x*x + z*z)/12.0}" iyz="0.0"
             izz="${m*(x*x + y*y)/12.0}"/>
  </xacro:macro>

  <!-- solid cylinder with its axis along the local z axis -->
  <xacro:macro name="cylinder_inertia" params="m r l">
    <inertia ixx="${m*(3.0*r*r + l*l)/12.0}" ixy="0.0" ixz="0.0"
             iyy="${m*(3.0*r*r + l*l)/12.0}" iyz="0.0"
             izz="${m*r*r/2.0}"/>
  </xacro:macro>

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

  <!-- ============================ wheel ============================ -->
  <!-- side: left|right; pos: front|rear; x_reflect: +1 front / -1 rear;
       y_reflect: +1 left / -1 right; axis_sign: sign of the joint axis along y -->
  <xacro:macro name="wheel" params="side pos x_reflect y_reflect axis_sign:=1">
    <joint name="${side}_${pos}_wheel_joint" type="continuous">
      <parent link="base_link"/>
      <child link="${side}_${pos}_wheel"/>
      <origin xyz="${x_reflect*wheel_x} ${y_reflect*wheel_y} ${wheel_z}" rpy="0 0 0"/>
      <axis xyz="0 ${axis_sign} 0"/>
      <limit effort="${wheel_effort}" velocity="${wheel_velocity}"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${side}_${pos}_wheel">
      <visual>
        <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
        <geometry><cylinder radius="${wheel_radius}" length="${wheel_width}"/></geometry>
        <material name="dark"/>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
        <geometry><cylinder radius="${wheel_radius}" length="${wheel_width}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
        <mass value="${wheel_mass}"/>
        <xacro:cylinder_inertia m="${wheel_mass}" r="${wheel_radius}" l="${wheel_width}"/>
      </inertial>
    </link>
  </xacro:macro>

  <xacro:wheel side="left"  pos="front" x_reflect="1"  y_reflect="1"/>
  <xacro:wheel side="left"  pos="rear"  x_reflect="-1" y_reflect="1"/>
  <xacro:wheel side="right" pos="front" x_reflect="1"  y_reflect="-1"/>
  <xacro:wheel side="right" pos="rear"  x_reflect="-1" y_reflect="-1"/>

  <!-- A root without inertia: KDL (robot_state_publisher) ignores a root link's inertia. -->
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>
</robot>
