# expect: 11:81 hardware.motor_defaults.limits.max_effort: 25 is above the URDF effort limit 20 of joint LF_HAA: the driver would allow what the model forbids
# expect: 16:30 hardware.motors.LF_HAA.limits.min_position: -1 is below the URDF lower limit -0.8 of joint LF_HAA: the driver would allow what the model forbids
# expect: 16:69 hardware.motors.LF_HAA.limits.max_velocity: 30 is above the URDF velocity limit 20 of joint LF_HAA: the driver would allow what the model forbids
# Driver limits beyond the URDF limits [-0.8, 0.8], 20 rad/s, 20 Nm of LF_HAA.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95, limits: {max_effort: 25.0}}
  motors:
    LF_HAA:
      id: 1
      bus: 1
      limits: {min_position: -1.0, max_position: 0.5, max_velocity: 30.0}
