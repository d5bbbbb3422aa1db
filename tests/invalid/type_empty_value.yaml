# expect: 5:1 urdf: expected a mapping, got nothing (an empty value)
# A key with nothing after it.
schema_version: 1
name: quadruped
urdf:
joints: [LF_HAA]
