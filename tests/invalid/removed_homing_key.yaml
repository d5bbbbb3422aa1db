# expect: 8:1 homing: `homing` was replaced by named postures
# The seed-era homing section: replaced by named postures.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
homing:
  phases: [3.0]
  joints:
    LF_HFE: {qf: 0.6}
