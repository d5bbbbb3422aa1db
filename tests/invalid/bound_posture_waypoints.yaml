# expect: 11:7 postures.wave.waypoints: allows at most 4 entries, has 5
# At most four waypoints per posture.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
postures:
  wave:
    waypoints:
      - {duration: 1.0, joints: {LF_HFE: 0.1}}
      - {duration: 1.0, joints: {LF_HFE: 0.2}}
      - {duration: 1.0, joints: {LF_HFE: 0.3}}
      - {duration: 1.0, joints: {LF_HFE: 0.4}}
      - {duration: 1.0, joints: {LF_HFE: 0.5}}
    duration: 1.0
    joints: {LF_HFE: 0.0}
