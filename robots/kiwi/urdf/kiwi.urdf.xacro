<?xml version="1.0"?>
<!--
  kiwi: three omni wheels (rollers at 90 deg to the wheel plane, not modelled), equally
  spaced on a circle, the first on the +x axis, the others anticlockwise.

  Frames: base_link is the root, z up, x forward, y left.
  Wheel i sits at yaw i * 120 deg, centre 0.5 m from the base centre, radius 0.1 m; its
  joint axis points outward (local +x after the yaw), so a positive rate rolls the contact
  clockwise about the centre: the convention of ros2_controllers' omni_wheel_drive_controller.
-->
<robot name="kiwi" xmlns:xacro="http://www.ros.org/wiki/xacro">

  <xacro:property name="base_radius" value="0.45"/>
  <xacro:property name="base_height" value="0.1"/>
  <xacro:property name="base_mass" value="8.0"/>
  <xacro:property name="wheel_distance" value="0.5"/>
  <xacro:property name="wheel_z" value="0.0"/>
  <xacro:property name="wheel_radius" value="0.1"/>
  <xacro:property name="wheel_width" value="0.04"/>
  <xacro:property name="wheel_mass" value="0.4"/>

  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1.0"/></material>

  <link name="base_link">
    <visual>
      <geometry><cylinder radius="${base_radius}" length="${base_height}"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <geometry><cylinder radius="${base_radius}" length="${base_height}"/></geometry>
    </collision>
    <inertial>
      <mass value="${base_mass}"/>
      <inertia ixx="${base_mass*(3*base_radius*base_radius + base_height*base_height)/12}"
               ixy="0" ixz="0"
               iyy="${base_mass*(3*base_radius*base_radius + base_height*base_height)/12}"
               iyz="0" izz="${base_mass*base_radius*base_radius/2}"/>
    </inertial>
  </link>

  <!-- name: joint prefix; yaw: the wheel's direction from the centre [rad] -->
  <xacro:macro name="omni_wheel" params="name yaw">
    <joint name="${name}_wheel_joint" type="continuous">
      <parent link="base_link"/>
      <child link="${name}_wheel"/>
      <origin xyz="${wheel_distance*cos(yaw)} ${wheel_distance*sin(yaw)} ${wheel_z}"
              rpy="0 0 ${yaw}"/>
      <axis xyz="1 0 0"/>
      <limit effort="5.0" velocity="40.0"/>
    </joint>
    <link name="${name}_wheel">
      <visual>
        <origin xyz="0 0 0" rpy="0 ${pi/2} 0"/>
        <geometry><cylinder radius="${wheel_radius}" length="${wheel_width}"/></geometry>
        <material name="dark"/>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 ${pi/2} 0"/>
        <geometry><cylinder radius="${wheel_radius}" length="${wheel_width}"/></geometry>
      </collision>
      <inertial>
        <mass value="${wheel_mass}"/>
        <inertia ixx="${wheel_mass*wheel_radius*wheel_radius/2}" ixy="0" ixz="0"
                 iyy="${wheel_mass*(3*wheel_radius*wheel_radius + wheel_width*wheel_width)/12}"
                 iyz="0"
                 izz="${wheel_mass*(3*wheel_radius*wheel_radius + wheel_width*wheel_width)/12}"/>
      </inertial>
    </link>
  </xacro:macro>

  <xacro:omni_wheel name="front" yaw="0.0"/>
  <xacro:omni_wheel name="left" yaw="${2*pi/3}"/>
  <xacro:omni_wheel name="right" yaw="${4*pi/3}"/>

  <!-- A root without inertia: KDL (robot_state_publisher) ignores a root link's inertia. -->
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>
</robot>
