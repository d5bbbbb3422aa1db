# expect: 9:3 wheels.joints: missing required key 'RIGHT'; add `RIGHT:` (a differential drive needs the wheel joints LEFT and RIGHT, a list of joints each)
# A differential drive with one side.
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint, left_rear_wheel_joint]
