# expect: 6:9 urdf.file: cannot load 'urdf/quadruped.urdf.xacro': there is no file tests/invalid/urdf/quadruped.urdf.xacro (urdf.file is relative to the description)
# urdf.file names a file that does not exist.
schema_version: 1
name: quadruped
urdf:
  file: urdf/quadruped.urdf.xacro
