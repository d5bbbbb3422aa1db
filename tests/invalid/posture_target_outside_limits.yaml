# expect: 11:35 postures.stand.joints.LF_HFE: 2.5 is outside the URDF limits [-2.1, 2.1] of joint LF_HFE
# A posture target beyond the joint limit.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
postures:
  stand:
    duration: 3.0
    joints: {LF_HAA: 0.0, LF_HFE: 2.5}
hardware: {profile: mock}
