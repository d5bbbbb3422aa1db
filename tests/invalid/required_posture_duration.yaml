# expect: 9:3 postures.stand: missing required key 'duration'
# A posture without its duration.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
postures:
  stand:
    joints: {LF_HFE: 0.5}
