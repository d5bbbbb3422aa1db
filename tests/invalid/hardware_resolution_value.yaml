# expect: 9:84 hardware.motor_defaults.resolutions.position: 12 is not one of 0, 8, 16, 32, 64
# A resolution the plugin does not know (0, 8, 16, 32 or 64).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95, resolutions: {position: 12}}
  motors:
    LF_HAA: {id: 1, bus: 1}
