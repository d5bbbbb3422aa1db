# expect: 8:12 hardware.profile: "gazebo-sim" is not one of "pi3hat", "gazebo", "mock", "custom"
# A hardware profile that does not exist.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
hardware:
  profile: gazebo-sim
