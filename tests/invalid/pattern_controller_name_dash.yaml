# expect: 8:20 ros.controller_name: "omni-controller" must start with a letter and contain only letters, digits and underscores
# A dash in the controller name.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
ros:
  controller_name: omni-controller
