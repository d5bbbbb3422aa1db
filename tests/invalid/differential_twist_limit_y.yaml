# expect: 14:29 wheels.twist_limits.y: a differential drive cannot produce or observe linear.y (vy)
# A lateral speed limit on a base that cannot move sideways.
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
hardware:
  profile: gazebo
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint, left_rear_wheel_joint]
    RIGHT: [right_front_wheel_joint, right_rear_wheel_joint]
  twist_limits: {x: 1.2, y: 0.5, z: 2.0}
