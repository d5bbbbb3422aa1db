<?xml version="1.0"?>
<!--
  mulinex_description/urdf/leg.xacro

  Simplified Mulinex-like 2-DoF leg (HFE + KFE, both about y) with either a
  mecanum wheel (plain cylinder, rollers not modelled) or a fixed sphere
  (point) foot at the end of the lower leg.

  Joint / link naming per leg (prefix = LF | LH | RF | RH):
    <prefix>_HFE       base_link        -> <prefix>_UPPER_LEG  revolute, axis 0 1 0
    <prefix>_KFE       <prefix>_UPPER_LEG -> <prefix>_LOWER_LEG revolute, axis 0 1 0
    feet = mecanum:
    <prefix>_WHEEL_JNT <prefix>_LOWER_LEG -> <prefix>_WHEEL     continuous, axis 0 <wheel_axis_sign> 0
    feet = point:
    <prefix>_FOOT_JNT  <prefix>_LOWER_LEG -> <prefix>_FOOT      fixed

  At q = 0 both leg segments point straight down (-z). The wheel joint sits
  at the lower-leg end, offset laterally outward by wheel_offset_y (0.038 m).
-->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- ============================ properties ============================ -->
  <xacro:property name="upper_leg_length" value="0.2"/>
  <xacro:property name="upper_leg_width" value="0.04"/>
  <xacro:property name="upper_leg_mass" value="0.8"/>

  <xacro:property name="lower_leg_length" value="0.2"/>
  <xacro:property name="lower_leg_width" value="0.03"/>
  <xacro:property name="lower_leg_mass" value="0.4"/>

  <xacro:property name="wheel_offset_y" value="0.038"/>
  <xacro:property name="wheel_radius" value="0.05"/>
  <xacro:property name="wheel_width" value="0.03"/>
  <xacro:property name="wheel_mass" value="0.3"/>
  <xacro:property name="wheel_effort" value="5.0"/>
  <xacro:property name="wheel_velocity" value="30.0"/>

  <xacro:property name="foot_radius" value="0.02"/>
  <xacro:property name="foot_mass" value="0.05"/>

  <xacro:property name="hfe_lower" value="-2.1"/>
  <xacro:property name="hfe_upper" value="2.1"/>
  <xacro:property name="kfe_lower" value="-2.6"/>
  <xacro:property name="kfe_upper" value="2.6"/>
  <xacro:property name="joint_effort" value="20.0"/>
  <xacro:property name="joint_velocity" value="20.0"/>

  <!-- ============================ materials ============================ -->
  <material name="mlx_grey"><color rgba="0.6 0.6 0.6 1.0"/></material>
  <material name="mlx_dark"><color rgba="0.15 0.15 0.15 1.0"/></material>
  <material name="mlx_red"><color rgba="0.8 0.1 0.1 1.0"/></material>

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

  <!-- ============================ wheel ============================ -->
  <!-- mecanum wheel modelled as a plain cylinder (radius 0.05).
       y_reflect: +1 left / -1 right (lateral offset outward);
       axis_sign: sign of the wheel joint axis along y -->
  <xacro:macro name="mecanum_wheel" params="prefix parent y_reflect axis_sign">
    <joint name="${prefix}_WHEEL_JNT" type="continuous">
      <parent link="${parent}"/>
      <child link="${prefix}_WHEEL"/>
      <origin xyz="0 ${y_reflect*wheel_offset_y} ${-lower_leg_length}" rpy="0 0 0"/>
      <axis xyz="0 ${axis_sign} 0"/>
      <limit effort="${wheel_effort}" velocity="${wheel_velocity}"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_WHEEL">
      <visual>
        <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
        <geometry><cylinder radius="${wheel_radius}" length="${wheel_width}"/></geometry>
        <material name="mlx_dark"/>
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

  <!-- ============================ point foot ============================ -->
  <xacro:macro name="point_foot" params="prefix parent">
    <joint name="${prefix}_FOOT_JNT" type="fixed">
      <parent link="${parent}"/>
      <child link="${prefix}_FOOT"/>
      <origin xyz="0 0 ${-lower_leg_length}" rpy="0 0 0"/>
    </joint>
    <link name="${prefix}_FOOT">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry><sphere radius="${foot_radius}"/></geometry>
        <material name="mlx_dark"/>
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

  <!-- ============================ leg ============================ -->
  <!-- prefix: LF|LH|RF|RH; parent: link the HFE joint is attached to;
       x_reflect: +1 front / -1 hind; y_reflect: +1 left / -1 right;
       wheel_axis_sign: sign of the wheel joint axis along y;
       hip_x / hip_y / hip_z: unsigned HFE position in parent (reflected by x_reflect / y_reflect);
       feet: mecanum|point -->
  <xacro:macro name="mulinex_leg"
               params="prefix parent x_reflect y_reflect wheel_axis_sign feet:=mecanum hip_x:=0.235 hip_y:=0.15 hip_z:=0.0">
    <xacro:unless value="${feet in ['mecanum', 'point']}">
      ${xacro.fatal("mulinex_leg: feet must be 'mecanum' or 'point', got '" + feet + "'")}
    </xacro:unless>

    <!-- hip flexion/extension -->
    <joint name="${prefix}_HFE" type="revolute">
      <parent link="${parent}"/>
      <child link="${prefix}_UPPER_LEG"/>
      <origin xyz="${x_reflect*hip_x} ${y_reflect*hip_y} ${hip_z}" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${hfe_lower}" upper="${hfe_upper}" effort="${joint_effort}" velocity="${joint_velocity}"/>
      <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="${prefix}_UPPER_LEG">
      <visual>
        <origin xyz="0 0 ${-upper_leg_length/2}" rpy="0 0 0"/>
        <geometry><box size="${upper_leg_width} ${upper_leg_width} ${upper_leg_length}"/></geometry>
        <material name="mlx_red"/>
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
        <geometry><box size="${lower_leg_width} ${lower_leg_width} ${lower_leg_length}"/></geometry>
        <material name="mlx_grey"/>
      </visual>
      <collision>
        <origin xyz="0 0 ${-lower_leg_length/2}" rpy="0 0 0"/>
        <geometry><box size="${lower_leg_width} ${lower_leg_width} ${lower_leg_length}"/></geometry>
      </collision>
      <inertial>
        <origin xyz="0 0 ${-lower_leg_length/2}" rpy="0 0 0"/>
        <mass value="${lower_leg_mass}"/>
        <xacro:box_inertia m="${lower_leg_mass}" x="${lower_leg_width}" y="${lower_leg_width}" z="${lower_leg_length}"/>
      </inertial>
    </link>

    <xacro:if value="${feet == 'mecanum'}">
      <xacro:mecanum_wheel prefix="${prefix}" parent="${prefix}_LOWER_LEG"
                           y_reflect="${y_reflect}" axis_sign="${wheel_axis_sign}"/>
    </xacro:if>
    <xacro:if value="${feet == 'point'}">
      <xacro:point_foot prefix="${prefix}" parent="${prefix}_LOWER_LEG"/>
    </xacro:if>
  </xacro:macro>

</robot>
