# expect: 6:9 urdf.file: cannot load 'urdf/undefined_property.urdf.xacro': xacro failed: name 'joint_lower' is not defined when evaluating expression 'joint_lower'
# The xacro uses a property it never defines.
schema_version: 1
name: broken
urdf:
  file: urdf/undefined_property.urdf.xacro
