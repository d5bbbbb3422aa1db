# expect: 10:11 homing.joints: expected a mapping, got a list
# homing.joints written as a list.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
homing:
  phases: [3.0]
  joints: [LF_HFE]
