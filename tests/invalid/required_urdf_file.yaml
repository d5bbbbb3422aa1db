# expect: 5:1 urdf: missing required key 'file'
# urdf without its file (reported at the urdf key).
schema_version: 1
name: quadruped
urdf:
  base_link: base_link
