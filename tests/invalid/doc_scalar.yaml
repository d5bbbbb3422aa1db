# expect: 3:1 -: the description must be a mapping of keys (schema_version, name, urdf, ...), got a string 'quadruped'
# The document is a single string.
quadruped
