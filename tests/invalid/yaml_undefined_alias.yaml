# expect: 7:24 -: YAML syntax error: found undefined alias *knees; define the anchor &knees before using it
# An alias to an anchor that is never defined.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
second_encoder_joints: *knees
