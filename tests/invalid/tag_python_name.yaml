# expect: 7:18 joints[1]: the YAML tag !!python/name:os.system is not allowed
# A python/name tag on a scalar.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, !!python/name:os.system LF_HFE]
