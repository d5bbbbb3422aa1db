# expect: urdf/malformed.urdf.xacro:6:3 -: xacro failed: mismatched tag: line 6, column 2
# The xacro is not well-formed XML.
schema_version: 1
name: broken
urdf:
  file: urdf/malformed.urdf.xacro
