# expect: 13:3 wheels.driveshaft: 'driveshaft' does not apply when wheels.drive is 'differential'
# expect: 14:3 wheels.mecanum_angle: 'mecanum_angle' does not apply when wheels.drive is 'differential'
# driveshaft and mecanum_angle belong to mecanum drives (and the incomplete driveshaft is not reported again).
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint]
    RIGHT: [right_front_wheel_joint]
  driveshaft: {x: 0.235}
  mecanum_angle: 135
