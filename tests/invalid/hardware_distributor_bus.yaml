# expect: 14:25 hardware.distributors.dist.bus: distributors must be on bus 5 (the plugin throws "The distributor have to stay on bus 5")
# A power distributor off bus 5 (the plugin throws).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
distributors: [dist]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
  distributors:
    dist: {id: 32, bus: 1}
