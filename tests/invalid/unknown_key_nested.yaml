# expect: 8:3 urdf.base_lnk: unknown key 'base_lnk' under urdf; did you mean 'base_link'?
# expect: 11:3 homing.phase: unknown key 'phase' under homing; did you mean 'phases'?
# Misspelt keys below urdf and homing.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
  base_lnk: base_link
joints: [LF_HFE]
homing:
  phase: [3.0]
