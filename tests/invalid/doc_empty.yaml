# expect: 1:1 -: the description must be a mapping of keys (schema_version, name, urdf, ...), got an empty file
# A file with nothing but comments is an empty document.
