# expect: 7:14 -: YAML syntax error: found character that cannot start any token: '@'; quote the value
# A plain value starting with the reserved character @.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
description: @mulinex quadruped
