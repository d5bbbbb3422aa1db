# expect: 13:11 wheels.joints: does not have enough properties
# expect: 14:3 wheels.mecanum_angle: 'mecanum_angle' does not apply when wheels.drive is 'rollers'
# Two roller wheels cannot determine three twist components, and mecanum's fixed-layout
# geometry keys do not apply to roller wheels (each wheel's roller is its own).
schema_version: 1
name: octocar
urdf:
  file: ../../robots/octocar/urdf/octocar.urdf.xacro
hardware:
  profile: gazebo
wheels:
  drive: rollers
  joints: {L1: L1_WHEEL_JNT, R1: R1_WHEEL_JNT}
  mecanum_angle: 45
