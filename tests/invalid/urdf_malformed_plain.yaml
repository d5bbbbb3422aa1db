# expect: 6:9 urdf.file: cannot load 'urdf/malformed_plain.urdf': the URDF is not well-formed XML: mismatched tag: line 6, column 2
# A plain .urdf that is not well-formed XML.
schema_version: 1
name: broken
urdf:
  file: urdf/malformed_plain.urdf
