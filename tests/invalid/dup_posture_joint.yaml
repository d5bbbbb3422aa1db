# expect: 14:7 postures.stand.joints.LF_HFE: duplicate key 'LF_HFE' (first defined at line 12, again at line 14)
# The same joint twice in one posture.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE, LF_KFE]
postures:
  stand:
    duration: 3.0
    joints:
      LF_HFE: 0.6
      LF_KFE: -1.2
      LF_HFE: 0.5
