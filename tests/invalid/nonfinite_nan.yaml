# expect: 8:20 command.input_frequency: .nan is not a finite number
# NaN is not a number a controller can use.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
command:
  input_frequency: .nan
