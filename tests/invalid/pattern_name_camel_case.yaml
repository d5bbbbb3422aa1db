# expect: 4:7 name: "OmniQuad" must be lower snake_case (letters, digits, single underscores), starting with a letter, e.g. my_robot
# Robot names are lower snake_case.
schema_version: 1
name: OmniQuad
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
