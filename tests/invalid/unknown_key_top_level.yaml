# expect: 7:1 distributor: unknown key 'distributor' at the top level; did you mean 'distributors'?
# A misspelt top-level key.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
distributor: [dist_left]
