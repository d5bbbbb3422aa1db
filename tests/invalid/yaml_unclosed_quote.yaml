# expect: 7:14 -: YAML syntax error: a quoted scalar that starts here is not closed before the end of the file
# A quoted string that is never closed.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
description: "three joints per leg
hardware:
  mode: hardware
