# expect: 6:9 urdf.file: cannot load '../../robots/omniquad/urdf/omniquad.urdf.xacro': xacro failed: mulinex_leg: feet must be 'mecanum' or 'point', got 'wheel'
# A feet value the omniquad xacro refuses.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  args: {feet: wheel}
  packages: {mulinex_description: ../../robots/omniquad/urdf/mulinex_description}
