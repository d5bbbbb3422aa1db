# expect: 12:18 homing.joints.LF_HAA.qi: -0.9 is outside the URDF limits [-0.8, 0.8] of joint LF_HAA
# expect: 13:18 homing.joints.LF_HFE.qm: -3 is outside the URDF limits [-2.1, 2.1] of joint LF_HFE
# Mid and initial homing positions beyond the joint limits.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
homing:
  phases: [1.0, 2.0]
  joints:
    LF_HAA: {qi: -0.9, qm: 0.0, qf: 0.0}
    LF_HFE: {qm: -3.0, qf: 0.5}
hardware: {profile: mock}
