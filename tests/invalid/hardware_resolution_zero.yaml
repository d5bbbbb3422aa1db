# expect: 11:56 hardware.motors.LF_HAA.resolutions.temperature: the controller claims LF_HAA/temperature, which the plugin exports only with a non-zero temperature_res
# A claimed interface (temperature) with resolution 0: the plugin would not export it.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1, resolutions: {temperature: 0}}
