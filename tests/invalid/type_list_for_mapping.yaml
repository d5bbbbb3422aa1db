# expect: 11:13 postures.stand.joints: expected a mapping, got a list
# The joints of a posture written as a list.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
postures:
  stand:
    duration: 3.0
    joints: [LF_HFE]
