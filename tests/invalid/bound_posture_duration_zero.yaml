# expect: 9:20 postures.rest.duration: 0 must be greater than 0
# A posture reached in zero seconds (omni_controller commands NaN for a cycle).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
postures:
  rest: {duration: 0, joints: {LF_HFE: 0.0}}
