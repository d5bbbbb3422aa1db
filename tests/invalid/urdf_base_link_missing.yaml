# expect: 7:14 urdf.base_link: link 'base' is not in the URDF; did you mean 'base_link'?
# A base link that is not in the URDF.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
  base_link: base
joints: [LF_HAA]
hardware: {profile: mock}
