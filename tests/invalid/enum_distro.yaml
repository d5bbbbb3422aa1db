# expect: 8:11 ros.distro: "jazy" is not one of "jazzy", "humble"; did you mean 'jazzy'?
# An unsupported ROS distribution.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
ros:
  distro: jazy
