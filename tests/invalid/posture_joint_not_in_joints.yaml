# expect: 14:7 postures.stand.joints.LF_KFE: 'LF_KFE' is not in joints
# expect: 15:7 postures.stand.joints.LF_HFX: 'LF_HFX' is not in joints
# Posture targets for joints that are not commanded.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
postures:
  stand:
    duration: 3.0
    joints:
      LF_HFE: 0.6
      LF_KFE: -1.2
      LF_HFX: 0.1
hardware: {profile: mock}
