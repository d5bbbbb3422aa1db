<?xml version="1.0"?>
<!-- A wheel without a <limit> element: the URDF gives no effort limit for max_effort. -->
<robot name="no_effort_limit">
  <link name="base_link"/>
  <joint name="wheel" type="continuous">
    <parent link="base_link"/><child link="tyre"/><axis xyz="0 1 0"/>
  </joint>
  <link name="tyre"/>
</robot>
