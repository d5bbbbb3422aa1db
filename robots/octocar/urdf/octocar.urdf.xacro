<?xml version="1.0"?>
<!--
  octocar: 8-wheel mecanum platform (no legs), written for mulinex-gen's examples: the
  `rollers` drive (any number of roller wheels anywhere), with wheels off a rectangle and two
  wheel sizes.

  Frames: base_link is the root, z up, x forward, y left.
  Wheels: L1 .. L4 on the left from front to hind at x = 0.45, 0.15, -0.15, -0.45, R1 .. R4
  likewise on the right. The outer pairs (1, 4) sit at y = +-0.22 with a rolling radius of
  0.05 m; the inner pairs (2, 3) stick out to y = +-0.27 and are larger, 0.065 m, their
  centres higher so that every wheel touches the ground at z = -0.08.
  Left wheel joints rotate about +y, right wheel joints about -y (mirrored).

  The rollers are modelled as in robots/hexacar (8 passive roller joints per wheel, tilted by
  45 deg): the front half of the base in the front corners' pattern (left: contact roller axis
  parallel to (1,-1,0), right: (1,1,0)), the hind half in the hind corners' (the X pattern
  of a four-wheel mecanum base, twice).
-->
<robot name="octocar" xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- ============================ properties ============================ -->
  <xacro:property name="base_length" value="1.1"/>
  <xacro:property name="base_width" value="0.44"/>
  <xacro:property name="base_height" value="0.12"/>
  <xacro:property name="base_mass" value="20.0"/>

  <xacro:property name="ground_z" value="-0.08"/>  <!-- every wheel's contact height -->

  <xacro:property name="hub_radius" value="0.03"/>
  <xacro:property name="hub_width" value="0.01"/>
  <xacro:property name="hub_mass" value="0.3"/>

  <xacro:property name="n_rollers" value="8"/>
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
  <!-- one passive roller, i = index, s = roller tilt sign (+1: contact axis (1,-1,0), -1: (1,1,0)),
       rc = the roller centres' distance from the spin axis, rr = the roller radius -->
  <!-- In the roller link the cylinder's local z axis is rotated onto the roller
       axis: Rz(s*tilt) * Rx(pi/2) maps z to (s, -1, 0)/sqrt(2), which is parallel
       to the joint axis (1, -s, 0)/sqrt(2). Passive joints: no <limit>. -->
  <xacro:macro name="mecanum_roller" params="prefix i s rc rr">
    <xacro:property name="beta" value="${i*2.0*pi/n_rollers}"/>
    <joint name="${prefix}_ROLLER_${i}" type="continuous">
      <parent link="${prefix}_WHEEL"/>
      <child link="${prefix}_ROLLER_${i}_LINK"/>
      <origin xyz="${-rc*sin(beta)} 0 ${-rc*cos(beta)}"
              rpy="0 ${beta} 0"/>
      <axis xyz="${cos(roller_tilt)} ${-s*sin(roller_tilt)} 0"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_ROLLER_${i}_LINK">
      <visual>
        <origin xyz="0 0 0" rpy="${pi/2} 0 ${s*roller_tilt}"/>
        <geometry><cylinder radius="${rr}" length="${roller_length}"/></geometry>
        <material name="dark"/>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="${pi/2} 0 ${s*roller_tilt}"/>
        <geometry><cylinder radius="${rr}" length="${roller_length}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 0" rpy="${pi/2} 0 ${s*roller_tilt}"/>
        <mass value="${roller_mass}"/>
        <xacro:cylinder_inertia m="${roller_mass}" r="${rr}" l="${roller_length}"/>
      </inertial>
    </link>
  </xacro:macro>

  <!-- rollers i .. n_rollers-1 (recursive loop) -->
  <xacro:macro name="mecanum_rollers" params="prefix i s rc rr">
    <xacro:mecanum_roller prefix="${prefix}" i="${i}" s="${s}" rc="${rc}" rr="${rr}"/>
    <xacro:if value="${i + 1 &lt; n_rollers}">
      <xacro:mecanum_rollers prefix="${prefix}" i="${i + 1}" s="${s}" rc="${rc}" rr="${rr}"/>
    </xacro:if>
  </xacro:macro>

  <!-- ============================ wheel ============================ -->
  <!-- x, y: the wheel centre; axis_sign: sign of the wheel joint axis along y; s: the roller
       diagonal; rc, rr: the rollers (rolling radius rc + rr) -->
  <xacro:macro name="mecanum_wheel" params="prefix x y axis_sign s rc rr">
    <joint name="${prefix}_WHEEL_JNT" type="continuous">
      <parent link="base_link"/>
      <child link="${prefix}_WHEEL"/>
      <origin xyz="${x} ${y} ${ground_z + rc + rr}" rpy="0 0 0"/>
      <axis xyz="0 ${axis_sign} 0"/>
      <limit effort="${wheel_effort}" velocity="${wheel_velocity}"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_WHEEL">
      <!-- thin hub disc only (radius 0.03 < the rolling radius) -->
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
    <xacro:mecanum_rollers prefix="${prefix}" i="0" s="${s}" rc="${rc}" rr="${rr}"/>
  </xacro:macro>

  <!-- the front half in the front corners' roller pattern, the hind half in the hind
       corners'; the outer wheels 0.038 + 0.012 = 0.05 m, the inner 0.049 + 0.016 = 0.065 m -->
  <xacro:mecanum_wheel prefix="L1" x="0.45"  y="0.22"  axis_sign="1"  s="1"  rc="0.038" rr="0.012"/>
  <xacro:mecanum_wheel prefix="L2" x="0.15"  y="0.27"  axis_sign="1"  s="1"  rc="0.049" rr="0.016"/>
  <xacro:mecanum_wheel prefix="L3" x="-0.15" y="0.27"  axis_sign="1"  s="-1" rc="0.049" rr="0.016"/>
  <xacro:mecanum_wheel prefix="L4" x="-0.45" y="0.22"  axis_sign="1"  s="-1" rc="0.038" rr="0.012"/>
  <xacro:mecanum_wheel prefix="R1" x="0.45"  y="-0.22" axis_sign="-1" s="-1" rc="0.038" rr="0.012"/>
  <xacro:mecanum_wheel prefix="R2" x="0.15"  y="-0.27" axis_sign="-1" s="-1" rc="0.049" rr="0.016"/>
  <xacro:mecanum_wheel prefix="R3" x="-0.15" y="-0.27" axis_sign="-1" s="1"  rc="0.049" rr="0.016"/>
  <xacro:mecanum_wheel prefix="R4" x="-0.45" y="-0.22" axis_sign="-1" s="1"  rc="0.038" rr="0.012"/>

  <!-- A root without inertia: KDL (robot_state_publisher) ignores a root link's inertia. -->
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>
</robot>
