# expect: 11:3 wheels.mode: 'mode' does not apply when wheels.drive is 'none'
# expect: 12:3 wheels.twist_filter: 'twist_filter' does not apply when wheels.drive is 'none'
# Wheel modes and the twist filter need a drive with an IK.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
wheels:
  drive: none
  mode: direct
  twist_filter: {enabled: true}
