# expect: 12:18 homing.joints.LF_HFE.qf: 2.5 is outside the URDF limits [-2.1, 2.1] of joint LF_HFE
# A final homing position beyond the joint limit.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
homing:
  phases: [3.0]
  joints:
    LF_HAA: {qf: 0.0}
    LF_HFE: {qf: 2.5}
hardware: {profile: mock}
