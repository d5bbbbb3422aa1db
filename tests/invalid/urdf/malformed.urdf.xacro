<?xml version="1.0"?>
<!-- Not well-formed: <link name="base_link"> is never closed. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="base_link">
  <link name="l1"/>
</robot>
