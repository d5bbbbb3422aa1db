# expect: 8:1 -: YAML syntax error: found character that cannot start any token: a tab; indent YAML with spaces
# A tab used for indentation.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
hardware:
	mode: hardware
