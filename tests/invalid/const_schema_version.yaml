# expect: 3:17 schema_version: must be 1, got 2
# Only schema version 1 exists.
schema_version: 2
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
