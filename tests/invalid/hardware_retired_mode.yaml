# expect: 11:3 hardware.mode: hardware.mode was replaced by hardware.profile: write `profile: pi3hat` for `mode: hardware` (and fill hardware.motors), `profile: gazebo` for `mode: sim` (or `profile: mock` with `interfaces: sim`)
# expect: 12:3 hardware.plugin: hardware.plugin was replaced by hardware.profile: the pi3hat profile writes pi3hat_hw_interface/MoteusPi3Hat_Interface (the old default Pi3HatHardwareInterface does not exist)
# expect: 13:3 hardware.parameters: hardware.parameters was replaced: the pi3hat plugin's <hardware> params go under hardware.pi3hat (timeout_ns, min_tx_wait_ns, ...), a custom plugin's under hardware.custom.parameters
# An old description: hardware.mode and hardware.plugin are retired.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  mode: hardware
  plugin: pi3hat_hw_interface/Pi3HatHardwareInterface
  parameters: {timeout_ns: 0}
