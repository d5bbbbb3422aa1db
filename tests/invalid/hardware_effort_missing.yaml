# expect: 13:5 hardware.motors.wheel: joint wheel has no URDF effort limit: set hardware.motors.wheel.limits.max_effort (the plugin clamps the feed-forward torque to max_effort, so 0 would zero it)
# A wheel whose URDF gives no effort limit, so max_effort must be given.
schema_version: 1
name: roller
urdf:
  file: urdf/no_effort_limit.urdf
wheels:
  drive: none
joints: [wheel]
hardware:
  motor_defaults: {transmission: 9.0, kp: 0.0, kd: 0.5}
  motors:
    wheel: {id: 1, bus: 1}
