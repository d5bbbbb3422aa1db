# expect: 9:20 command.best_effort_qos: expected true or false, got a string 'true'; remove the quotes
# expect: 10:20 command.input_frequency: got a string '100'; remove the quotes
# A boolean and a number in quotes.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
command:
  best_effort_qos: "true"
  input_frequency: "100"
