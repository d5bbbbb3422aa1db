# expect: 11:30 hardware.mock.calculate_dynamics: with calculate_dynamics GenericSystem refuses joint 'LF_HAA', commanded by effort only ("has to have 'position', 'velocity', or 'acceleration' interface!")
# GenericSystem with calculate_dynamics and effort-commanded joints of the sim set.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  profile: mock
  interfaces: sim
  mock: {calculate_dynamics: true}
