# expect: 8:13 -: YAML syntax error: did not find expected ',' or ']' (while parsing a flow sequence at line 7, column 9)
# A flow list that is never closed.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE
distributors: [dist_left]
