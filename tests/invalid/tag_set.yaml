# expect: 7:15 distributors: the YAML tag !!set is not allowed
# A YAML set (!!set), which builds a Python set.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
distributors: !!set {dist_left, dist_right}
