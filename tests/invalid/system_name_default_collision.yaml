# expect: 8:16 distributors[0]: 'Pi3Hat' is the name of the ros2_control system (hardware.system_name defaults to it)
# A distributor named like the default system name Pi3Hat.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
distributors: [Pi3Hat]
