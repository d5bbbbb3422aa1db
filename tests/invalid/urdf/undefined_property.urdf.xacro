<?xml version="1.0"?>
<!-- Uses ${joint_lower}, which no xacro:property defines. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="base_link"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <axis xyz="0 1 0"/>
    <limit lower="${joint_lower}" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
</robot>
