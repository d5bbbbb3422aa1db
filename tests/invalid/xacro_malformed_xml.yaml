# expect: 6:9 urdf.file: cannot load 'urdf/malformed.urdf.xacro': xacro failed: mismatched tag: line 6, column 2
# The xacro is not well-formed XML.
schema_version: 1
name: broken
urdf:
  file: urdf/malformed.urdf.xacro
