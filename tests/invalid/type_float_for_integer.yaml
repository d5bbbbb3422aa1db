# expect: 8:16 ros.update_rate: expected an integer, got a number 500.5
# update_rate must be an integer.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
ros:
  update_rate: 500.5
