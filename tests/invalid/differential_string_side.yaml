# expect: 11:12 wheels.joints.RIGHT: expected a list, got a string 'right_front_wheel_joint'
# A differential side is a list, even with one wheel.
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint]
    RIGHT: right_front_wheel_joint
