# expect: 9:11 homing.phases: homing targets are set but homing.phases is empty, so no homing runs
# Homing targets without phases: no homing would run.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
homing:
  phases: []
  joints:
    LF_HFE: {qf: 0.6}
hardware: {profile: mock}
