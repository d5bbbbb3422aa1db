# expect: 7:14 description: the YAML tag !!python/object/apply:os.system is not allowed
# A tag that would run code in an unsafe loader.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
description: !!python/object/apply:os.system ["echo hacked"]
