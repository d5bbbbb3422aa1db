<?xml version="1.0"?>
<!-- Includes a file that does not exist. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="parts/does_not_exist.xacro"/>
  <link name="base_link"/>
</robot>
