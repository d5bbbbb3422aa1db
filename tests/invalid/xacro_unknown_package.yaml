# expect: 6:9 urdf.file: cannot load '../../robots/omniquad/urdf/omniquad.urdf.xacro': xacro failed: $(find mulinex_description): package 'mulinex_description' is not in urdf.packages (did you mean 'mulinex_descr'?); map it to its directory there (e.g. `packages: {mulinex_description: ../mulinex_description}`)
# $(find mulinex_description) with a misspelt package mapping.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  packages: {mulinex_descr: ../../robots/omniquad/urdf/mulinex_description}
