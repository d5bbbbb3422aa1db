# expect: 7:35 urdf.packages.mulinex_description: directory '../mulinex_description' of package 'mulinex_description' does not exist (paths are relative to this file)
# A package mapped to a directory that does not exist.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  packages: {mulinex_description: ../mulinex_description}
