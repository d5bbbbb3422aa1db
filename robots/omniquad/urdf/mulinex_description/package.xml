<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>mulinex_description</name>
  <version>0.1.0</version>
  <description>Simplified Mulinex-like leg and mecanum-wheel xacro macros used by the omniquad example of mulinex-gen.</description>
  <maintainer email="mulinex-gen@example.com">mulinex-gen</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>xacro</exec_depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
