# expect: 13:5 homing.joints.LF_HFE: duplicate key 'LF_HFE' (first defined at line 11, again at line 13); keep one of them
# The same joint twice under homing.joints.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE, LF_KFE]
homing:
  phases: [3.0]
  joints:
    LF_HFE: {qf: 0.6}
    LF_KFE: {qf: -1.2}
    LF_HFE: {qf: 0.5}
