# expect: 11:23 wheels.motion_limits.x.acceleration: -1.0 is below the minimum 0
# a negative bound is no bound: the schema refuses it.
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
wheels:
  drive: differential
  joints: {LEFT: [left_front_wheel_joint], RIGHT: [right_front_wheel_joint]}
  motion_limits:
    x: {acceleration: -1.0, jerk: 5.0}
