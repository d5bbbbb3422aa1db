# expect: 9:3 postures.Stand-Up: 'Stand-Up' is not allowed as a key here
# Posture names become ROS parameter and service names: lower snake_case.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
postures:
  Stand-Up: {duration: 2.0, joints: {LF_HFE: 0.5}}
