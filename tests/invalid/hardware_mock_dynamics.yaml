# expect: 10:30 hardware.mock.calculate_dynamics: with calculate_dynamics GenericSystem refuses the pi3hat interface set ("Got multiple (2) starting interfaces for joint 'LF_HAA' - this is not supported!")
# GenericSystem with calculate_dynamics and the pi3hat interface set (several command interfaces per joint).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  profile: mock
  mock: {calculate_dynamics: true}
