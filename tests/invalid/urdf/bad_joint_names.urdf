<?xml version="1.0"?>
<!-- Joint names that cannot become C++ identifiers: a keyword, a double underscore, a dash. -->
<robot name="keywords">
  <link name="base_link"/>
  <joint name="class" type="revolute">
    <parent link="base_link"/><child link="l1"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
  <joint name="hip__pitch" type="revolute">
    <parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l2"/>
  <joint name="wheel-left" type="continuous">
    <parent link="l2"/><child link="l3"/><axis xyz="0 1 0"/>
  </joint>
  <link name="l3"/>
</robot>
