# expect: 11:12 wheels.joints.RIGHT: expected a joint name or a non-empty list of joint names, got an empty list
# A differential side without wheels.
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint, left_rear_wheel_joint]
    RIGHT: []
