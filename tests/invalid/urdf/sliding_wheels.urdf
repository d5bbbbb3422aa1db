<?xml version="1.0"?>
<!-- Two drive wheels on lateral slides (prismatic along y): at slide 0 the track is 0.4 m,
     with both slides at their inner limit the wheels meet at y = 0 (no yaw authority). A
     passive caster ball carries the base. Used by the posture-kinematics tests. -->
<robot name="sliding_wheels">
  <link name="base_link">
    <collision><geometry><box size="0.4 0.2 0.1"/></geometry></collision>
  </link>
  <link name="left_carriage"/>
  <link name="right_carriage"/>
  <link name="left_wheel">
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <link name="right_wheel">
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <joint name="LEFT_SLIDE" type="prismatic">
    <parent link="base_link"/><child link="left_carriage"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="0.1" effort="100" velocity="0.5"/>
  </joint>
  <joint name="RIGHT_SLIDE" type="prismatic">
    <parent link="base_link"/><child link="right_carriage"/>
    <origin xyz="0 -0.2 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.2" upper="0.1" effort="100" velocity="0.5"/>
  </joint>
  <joint name="LEFT_WHEEL_JNT" type="continuous">
    <parent link="left_carriage"/><child link="left_wheel"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit effort="10" velocity="30"/>
  </joint>
  <joint name="RIGHT_WHEEL_JNT" type="continuous">
    <parent link="right_carriage"/><child link="right_wheel"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit effort="10" velocity="30"/>
  </joint>
</robot>
