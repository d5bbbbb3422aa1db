# expect: 8:1 name: duplicate key 'name' (first defined at line 4, again at line 8); keep one of them
# name given twice.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
name: quadruped2
