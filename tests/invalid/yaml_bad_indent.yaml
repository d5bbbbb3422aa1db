# expect: 9:4 -: YAML syntax error: mapping values are not allowed in this context; check the indentation, or quote a value that contains ': '
# A key indented deeper than its siblings.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
hardware:
  mode: hardware
   system_name: Pi3Hat
