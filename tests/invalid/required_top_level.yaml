# expect: 4:1 -: missing required key 'name'
# expect: 4:1 -: missing required key 'urdf'
# name and urdf are missing (reported at the document).
schema_version: 1
description: no name, no urdf
