# expect: 6:9 urdf.file: cannot load '../../robots/omniquad/urdf/omniquad.urdf.xacro': xacro failed: $(find mulinex_description): package 'mulinex_description' is not in urdf.packages
# $(find mulinex_description) without any package mapping.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
