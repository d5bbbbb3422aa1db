# expect: 9:12 homing.phases[0]: 0 must be greater than 0
# A homing phase of zero seconds.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
homing:
  phases: [0, 2.0]
