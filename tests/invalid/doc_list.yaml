# expect: 3:1 -: the description must be a mapping of keys (schema_version, name, urdf, ...), got a list
# The document is a list, not a mapping.
- schema_version: 1
- name: quadruped
