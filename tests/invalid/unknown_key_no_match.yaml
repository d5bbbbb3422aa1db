# expect: 8:3 command.frobnicate: unknown key 'frobnicate' under command; allowed keys: best_effort_qos, chainable, deadline_misses_to_inactive, deadline_qos, input_frequency
# An unknown key that resembles nothing: the allowed keys are listed.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
command:
  frobnicate: true
