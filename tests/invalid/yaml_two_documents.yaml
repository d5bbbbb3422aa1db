# expect: 7:1 -: YAML syntax error: found another document (expected a single document in the stream at line 3, column 1)
# Two YAML documents in one file.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
---
name: other
