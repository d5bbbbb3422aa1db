# expect: 6:9 urdf.file: cannot load 'urdf/missing_include.urdf.xacro': xacro failed: No such file or directory: tests/invalid/urdf/parts/does_not_exist.xacro
# The xacro includes a file that does not exist.
schema_version: 1
name: broken
urdf:
  file: urdf/missing_include.urdf.xacro
