# expect: 7:11 hardware: the YAML tag !include is not allowed
# An application-specific local tag.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
hardware: !include hardware.yaml
