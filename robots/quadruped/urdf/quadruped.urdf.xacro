<?xml version="1.0"?>
<!--
  quadruped: legged robot without wheels, 3 joints per leg.

  Frames: base_link is the root, z up, x forward, y left.
  Leg prefixes: LF = left front (+x,+y), LH = left hind (-x,+y),
                RF = right front (+x,-y), RH = right hind (-x,-y).
  Per leg:  <prefix>_HAA  revolute about x, [-0.8, 0.8] rad   (hip abduction/adduction)
            <prefix>_HFE  revolute about y, [-2.1, 2.1] rad   (hip flexion/extension)
            <prefix>_KFE  revolute about y, [-2.6, 2.6] rad   (knee flexion/extension)
            <prefix>_FOOT_JNT fixed, sphere foot of radius 0.02 at the lower-leg end.
  The HAA joints are at (+-0.235, +-0.15, 0); HFE is coincident with HAA
  (hip_offset_y = 0). Upper and lower legs are 0.2 m long and point straight
  down (-z) at q = 0.
-->
<robot name="quadruped" xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- ============================ properties ============================ -->
  <xacro:property name="base_length" value="0.5"/>
  <xacro:property name="base_width" value="0.3"/>
  <xacro:property name="base_height" value="0.1"/>
  <xacro:property name="base_mass" value="8.0"/>

  <xacro:property name="hip_x" value="0.235"/>
  <xacro:property name="hip_y" value="0.15"/>
  <xacro:property name="hip_z" value="0.0"/>
  <!-- lateral offset of HFE w.r.t. HAA (outward positive) -->
  <xacro:property name="hip_offset_y" value="0.0"/>
  <xacro:property name="hip_radius" value="0.03"/>
  <xacro:property name="hip_length" value="0.05"/>
  <xacro:property name="hip_mass" value="0.5"/>

  <xacro:property name="upper_leg_length" value="0.2"/>
  <xacro:property name="upper_leg_width" value="0.04"/>
  <xacro:property name="upper_leg_mass" value="0.8"/>
  <xacro:property name="lower_leg_length" value="0.2"/>
  <xacro:property name="lower_leg_radius" value="0.015"/>
  <xacro:property name="lower_leg_mass" value="0.4"/>
  <xacro:property name="foot_radius" value="0.02"/>
  <xacro:property name="foot_mass" value="0.05"/>

  <xacro:property name="haa_lower" value="-0.8"/>
  <xacro:property name="haa_upper" value="0.8"/>
  <xacro:property name="hfe_lower" value="-2.1"/>
  <xacro:property name="hfe_upper" value="2.1"/>
  <xacro:property name="kfe_lower" value="-2.6"/>
  <xacro:property name="kfe_upper" value="2.6"/>
  <xacro:property name="joint_effort" value="20.0"/>
  <xacro:property name="joint_velocity" value="20.0"/>

  <!-- ============================ materials ============================ -->
  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1.0"/></material>
  <material name="blue"><color rgba="0.1 0.3 0.8 1.0"/></material>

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

  <xacro:macro name="sphere_inertia" params="m r">
    <inertia ixx="${2.0*m*r*r/5.0}" ixy="0.0" ixz="0.0"
             iyy="${2.0*m*r*r/5.0}" iyz="0.0"
             izz="${2.0*m*r*r/5.0}"/>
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

  <!-- ============================ leg ============================ -->
  <!-- x_reflect: +1 front / -1 hind; y_reflect: +1 left / -1 right -->
  <xacro:macro name="leg" params="prefix x_reflect y_reflect">
    <!-- hip abduction/adduction -->
    <joint name="${prefix}_HAA" type="revolute">
      <parent link="base_link"/>
      <child link="${prefix}_HIP"/>
      <origin xyz="${x_reflect*hip_x} ${y_reflect*hip_y} ${hip_z}" rpy="0 0 0"/>
      <axis xyz="1 0 0"/>
      <limit lower="${haa_lower}" upper="${haa_upper}" effort="${joint_effort}" velocity="${joint_velocity}"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_HIP">
      <visual>
        <origin xyz="0 0 0" rpy="0 ${pi/2} 0"/>
        <geometry><cylinder radius="${hip_radius}" length="${hip_length}"/></geometry>
        <material name="dark"/>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 ${pi/2} 0"/>
        <geometry><cylinder radius="${hip_radius}" length="${hip_length}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 0" rpy="0 ${pi/2} 0"/>
        <mass value="${hip_mass}"/>
        <xacro:cylinder_inertia m="${hip_mass}" r="${hip_radius}" l="${hip_length}"/>
      </inertial>
    </link>

    <!-- hip flexion/extension -->
    <joint name="${prefix}_HFE" type="revolute">
      <parent link="${prefix}_HIP"/>
      <child link="${prefix}_UPPER_LEG"/>
      <origin xyz="0 ${y_reflect*hip_offset_y} 0" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${hfe_lower}" upper="${hfe_upper}" effort="${joint_effort}" velocity="${joint_velocity}"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_UPPER_LEG">
      <visual>
        <origin xyz="0 0 ${-upper_leg_length/2}" rpy="0 0 0"/>
        <geometry><box size="${upper_leg_width} ${upper_leg_width} ${upper_leg_length}"/></geometry>
        <material name="blue"/>
      </visual>
      <collision>
        <origin xyz="0 0 ${-upper_leg_length/2}" rpy="0 0 0"/>
        <geometry><box size="${upper_leg_width} ${upper_leg_width} ${upper_leg_length}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 ${-upper_leg_length/2}" rpy="0 0 0"/>
        <mass value="${upper_leg_mass}"/>
        <xacro:box_inertia m="${upper_leg_mass}" x="${upper_leg_width}" y="${upper_leg_width}" z="${upper_leg_length}"/>
      </inertial>
    </link>

    <!-- knee flexion/extension -->
    <joint name="${prefix}_KFE" type="revolute">
      <parent link="${prefix}_UPPER_LEG"/>
      <child link="${prefix}_LOWER_LEG"/>
      <origin xyz="0 0 ${-upper_leg_length}" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${kfe_lower}" upper="${kfe_upper}" effort="${joint_effort}" velocity="${joint_velocity}"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_LOWER_LEG">
      <visual>
        <origin xyz="0 0 ${-lower_leg_length/2}" rpy="0 0 0"/>
        <geometry><cylinder radius="${lower_leg_radius}" length="${lower_leg_length}"/></geometry>
        <material name="grey"/>
      </visual>
      <collision>
        <origin xyz="0 0 ${-lower_leg_length/2}" rpy="0 0 0"/>
        <geometry><cylinder radius="${lower_leg_radius}" length="${lower_leg_length}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 ${-lower_leg_length/2}" rpy="0 0 0"/>
        <mass value="${lower_leg_mass}"/>
        <xacro:cylinder_inertia m="${lower_leg_mass}" r="${lower_leg_radius}" l="${lower_leg_length}"/>
      </inertial>
    </link>

    <!-- point (sphere) foot -->
    <joint name="${prefix}_FOOT_JNT" type="fixed">
      <parent link="${prefix}_LOWER_LEG"/>
      <child link="${prefix}_FOOT"/>
      <origin xyz="0 0 ${-lower_leg_length}" rpy="0 0 0"/>
    </joint>
    <link name="${prefix}_FOOT">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry><sphere radius="${foot_radius}"/></geometry>
        <material name="dark"/>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry><sphere radius="${foot_radius}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <mass value="${foot_mass}"/>
        <xacro:sphere_inertia m="${foot_mass}" r="${foot_radius}"/>
      </inertial>
    </link>
  </xacro:macro>

  <xacro:leg prefix="LF" x_reflect="1"  y_reflect="1"/>
  <xacro:leg prefix="LH" x_reflect="-1" y_reflect="1"/>
  <xacro:leg prefix="RF" x_reflect="1"  y_reflect="-1"/>
  <xacro:leg prefix="RH" x_reflect="-1" y_reflect="-1"/>

  <!-- A root without inertia: KDL (robot_state_publisher) ignores a root link's inertia. -->
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>
</robot>
