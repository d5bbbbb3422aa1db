<?xml version="1.0"?>
<!-- A joint whose limits exclude 0, so the default homing target qf = 0 is out of range. -->
<robot name="offset_limits">
  <link name="base_link"/>
  <joint name="lift" type="revolute">
    <parent link="base_link"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="0.2" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="arm"/>
</robot>
