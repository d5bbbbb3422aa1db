# expect: 8:16 hardware.system_name: system name 'LF_HAA' is also a joint or distributor name
# A system name equal to a joint name.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
hardware:
  system_name: LF_HAA
joints: [LF_HAA]
