# expect: 9:11 homing.phases: allows at most 2 entries, has 3
# Homing has at most two phases.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
homing:
  phases: [1.0, 2.0, 3.0]
