# expect: urdf/malformed_plain.urdf:6:3 -: the URDF is not well-formed XML: mismatched tag; fix the XML
# A plain .urdf that is not well-formed XML.
schema_version: 1
name: broken
urdf:
  file: urdf/malformed_plain.urdf
