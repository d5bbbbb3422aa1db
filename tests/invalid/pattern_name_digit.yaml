# expect: 4:7 name: "3dog" must be lower snake_case (letters, digits, single underscores), starting with a letter, e.g. my_robot
# Robot names start with a letter.
schema_version: 1
name: 3dog
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
