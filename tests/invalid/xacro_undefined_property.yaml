# expect: urdf/undefined_property.urdf.xacro:9:19 -: xacro failed: name 'joint_lower' is not defined when evaluating expression 'joint_lower'
# The xacro uses a property it never defines.
schema_version: 1
name: broken
urdf:
  file: urdf/undefined_property.urdf.xacro
