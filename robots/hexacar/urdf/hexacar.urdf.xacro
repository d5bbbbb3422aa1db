<?xml version="1.0"?>
<!--
  hexacar: 6-wheel mecanum platform (no legs), written for mulinex-gen's examples.

  Frames: base_link is the root, z up, x forward, y left.
  Wheel prefixes: LF = left front (+x,+y), LM = left middle (0,+y), LH = left hind (-x,+y),
                  RF, RM, RH likewise on the right (-y).
  Left wheel joints rotate about +y, right wheel joints about -y (mirrored).

  The rollers are modelled as in robots/omnicar (8 passive roller joints per wheel on a
  circle of 0.038 m, cylinders of radius 0.012 m: outer wheel radius 0.05 m). The corner
  wheels form the usual X pattern (contact roller axis of LF and RH parallel to (1,-1,0),
  of LH and RF to (1,1,0)); the middle pair's rollers are the front pair's (LM like LF, RM
  like RF), the roller diagonal mulinex-gen's mecanum drive assumes for LM and RM.
-->
<robot name="hexacar" xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- ============================ properties ============================ -->
  <xacro:property name="base_length" value="0.9"/>
  <xacro:property name="base_width" value="0.46"/>
  <xacro:property name="base_height" value="0.12"/>
  <xacro:property name="base_mass" value="20.0"/>

  <xacro:property name="wheel_x" value="0.35"/>
  <xacro:property name="wheel_y" value="0.22"/>
  <xacro:property name="wheel_z" value="-0.03"/>
  <xacro:property name="wheel_radius" value="0.05"/>  <!-- = roller_centre_radius + roller_radius -->

  <xacro:property name="hub_radius" value="0.03"/>
  <xacro:property name="hub_width" value="0.01"/>
  <xacro:property name="hub_mass" value="0.3"/>

  <xacro:property name="n_rollers" value="8"/>
  <xacro:property name="roller_centre_radius" value="0.038"/>
  <xacro:property name="roller_radius" value="0.012"/>
  <xacro:property name="roller_length" value="0.03"/>
  <xacro:property name="roller_mass" value="0.01"/>
  <xacro:property name="roller_tilt" value="${pi/4}"/>

  <xacro:property name="wheel_effort" value="10.0"/>
  <xacro:property name="wheel_velocity" value="30.0"/>

  <!-- ============================ materials ============================ -->
  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1.0"/></material>
  <material name="orange"><color rgba="1.0 0.5 0.0 1.0"/></material>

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

  <!-- ============================ roller ============================ -->
  <!-- one passive roller, i = index, s = roller tilt sign (+1: contact axis (1,-1,0), -1: (1,1,0)) -->
  <!-- In the roller link the cylinder's local z axis is rotated onto the roller
       axis: Rz(s*tilt) * Rx(pi/2) maps z to (s, -1, 0)/sqrt(2), which is parallel
       to the joint axis (1, -s, 0)/sqrt(2). Passive joints: no <limit>. -->
  <xacro:macro name="mecanum_roller" params="prefix i s">
    <xacro:property name="beta" value="${i*2.0*pi/n_rollers}"/>
    <joint name="${prefix}_ROLLER_${i}" type="continuous">
      <parent link="${prefix}_WHEEL"/>
      <child link="${prefix}_ROLLER_${i}_LINK"/>
      <origin xyz="${-roller_centre_radius*sin(beta)} 0 ${-roller_centre_radius*cos(beta)}"
              rpy="0 ${beta} 0"/>
      <axis xyz="${cos(roller_tilt)} ${-s*sin(roller_tilt)} 0"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_ROLLER_${i}_LINK">
      <visual>
        <origin xyz="0 0 0" rpy="${pi/2} 0 ${s*roller_tilt}"/>
        <geometry><cylinder radius="${roller_radius}" length="${roller_length}"/></geometry>
        <material name="dark"/>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="${pi/2} 0 ${s*roller_tilt}"/>
        <geometry><cylinder radius="${roller_radius}" length="${roller_length}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 0" rpy="${pi/2} 0 ${s*roller_tilt}"/>
        <mass value="${roller_mass}"/>
        <xacro:cylinder_inertia m="${roller_mass}" r="${roller_radius}" l="${roller_length}"/>
      </inertial>
    </link>
  </xacro:macro>

  <!-- rollers i .. n_rollers-1 (recursive loop) -->
  <xacro:macro name="mecanum_rollers" params="prefix i s">
    <xacro:mecanum_roller prefix="${prefix}" i="${i}" s="${s}"/>
    <xacro:if value="${i + 1 &lt; n_rollers}">
      <xacro:mecanum_rollers prefix="${prefix}" i="${i + 1}" s="${s}"/>
    </xacro:if>
  </xacro:macro>

  <!-- ============================ wheel ============================ -->
  <!-- x_reflect: +1 front / 0 middle / -1 hind; y_reflect: +1 left / -1 right;
       axis_sign: sign of the wheel joint axis along y; s: the roller diagonal -->
  <xacro:macro name="mecanum_wheel" params="prefix x_reflect y_reflect axis_sign s">
    <joint name="${prefix}_WHEEL_JNT" type="continuous">
      <parent link="base_link"/>
      <child link="${prefix}_WHEEL"/>
      <origin xyz="${x_reflect*wheel_x} ${y_reflect*wheel_y} ${wheel_z}" rpy="0 0 0"/>
      <axis xyz="0 ${axis_sign} 0"/>
      <limit effort="${wheel_effort}" velocity="${wheel_velocity}"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_WHEEL">
      <!-- thin hub disc only (radius 0.03 < rolling radius 0.05) -->
      <visual>
        <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
        <geometry><cylinder radius="${hub_radius}" length="${hub_width}"/></geometry>
        <material name="orange"/>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
        <geometry><cylinder radius="${hub_radius}" length="${hub_width}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
        <mass value="${hub_mass}"/>
        <xacro:cylinder_inertia m="${hub_mass}" r="${hub_radius}" l="${hub_width}"/>
      </inertial>
    </link>
    <xacro:mecanum_rollers prefix="${prefix}" i="0" s="${s}"/>
  </xacro:macro>

  <!-- the corners in the X pattern (s = x_reflect * y_reflect), the middle pair like the
       front pair (s = y_reflect) -->
  <xacro:mecanum_wheel prefix="LF" x_reflect="1"  y_reflect="1"  axis_sign="1"  s="1"/>
  <xacro:mecanum_wheel prefix="LM" x_reflect="0"  y_reflect="1"  axis_sign="1"  s="1"/>
  <xacro:mecanum_wheel prefix="LH" x_reflect="-1" y_reflect="1"  axis_sign="1"  s="-1"/>
  <xacro:mecanum_wheel prefix="RF" x_reflect="1"  y_reflect="-1" axis_sign="-1" s="-1"/>
  <xacro:mecanum_wheel prefix="RM" x_reflect="0"  y_reflect="-1" axis_sign="-1" s="-1"/>
  <xacro:mecanum_wheel prefix="RH" x_reflect="-1" y_reflect="-1" axis_sign="-1" s="1"/>

  <!-- A root without inertia: KDL (robot_state_publisher) ignores a root link's inertia. -->
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>
</robot>
