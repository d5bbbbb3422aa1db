# expect: 15:8 wheels.motion_limits.y: a differential drive has no axis y
# motion limits bound the drive's axes only: a differential drive has no lateral axis.
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
hardware: {profile: mock}
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint]
    RIGHT: [right_front_wheel_joint]
  motion_limits:
    x: {acceleration: 1.0}
    y: {acceleration: 1.0}
