# expect: 8:20 command.input_frequency: -100 is below the minimum 1
# A negative command rate.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
command:
  input_frequency: -100
