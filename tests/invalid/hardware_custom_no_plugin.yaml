# expect: 10:3 hardware.custom: the custom profile needs its plugin: set hardware.custom.plugin to the pluginlib name (pkg/Class)
# The custom profile without its plugin.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  profile: custom
  custom: {parameters: {port: /dev/ttyUSB0}}
