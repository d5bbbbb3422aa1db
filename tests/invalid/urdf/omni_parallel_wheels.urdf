<?xml version="1.0"?>
<!-- Three omni wheels around a circle, all spin axes along +x: every wheel rolls along y, so
     no wheel can drive or measure vx (tests/invalid/omni_parallel_wheels.yaml). -->
<robot name="kiwi">
  <material name="grey">
    <color rgba="0.6 0.6 0.6 1.0"/>
  </material>
  <material name="dark">
    <color rgba="0.15 0.15 0.15 1.0"/>
  </material>
  <link name="base_link">
    <visual>
      <geometry>
        <cylinder length="0.1" radius="0.45"/>
      </geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <geometry>
        <cylinder length="0.1" radius="0.45"/>
      </geometry>
    </collision>
    <inertial>
      <mass value="8.0"/>
      <inertia ixx="0.4116666666666667" ixy="0" ixz="0" iyy="0.4116666666666667" iyz="0" izz="0.81"/>
    </inertial>
  </link>
  <joint name="front_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="front_wheel"/>
    <origin rpy="0 0 0" xyz="0.5 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="5.0" velocity="40.0"/>
  </joint>
  <link name="front_wheel">
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.1"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.1"/>
      </geometry>
    </collision>
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.0020000000000000005" ixy="0" ixz="0" iyy="0.0010533333333333334" iyz="0" izz="0.0010533333333333334"/>
    </inertial>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin rpy="0 0 0" xyz="-0.2499999999999999 0.43301270189221935 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="5.0" velocity="40.0"/>
  </joint>
  <link name="left_wheel">
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.1"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.1"/>
      </geometry>
    </collision>
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.0020000000000000005" ixy="0" ixz="0" iyy="0.0010533333333333334" iyz="0" izz="0.0010533333333333334"/>
    </inertial>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin rpy="0 0 0" xyz="-0.2500000000000002 -0.4330127018922192 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="5.0" velocity="40.0"/>
  </joint>
  <link name="right_wheel">
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.1"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.1"/>
      </geometry>
    </collision>
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.0020000000000000005" ixy="0" ixz="0" iyy="0.0010533333333333334" iyz="0" izz="0.0010533333333333334"/>
    </inertial>
  </link>
  <!-- A root without inertia: KDL (robot_state_publisher) ignores a root link's inertia. -->
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>
</robot>
