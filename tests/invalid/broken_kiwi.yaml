# expect: 22:10 wheels.drive: "omnii" is not one of "mecanum", "differential", "omni", "rollers", "none"; did you mean 'omni'?
# expect: 23:12 wheels.joints.FRONT: 'FRONT' is not allowed as a key here
# A broken copy of robots/kiwi: a misspelt drive.
schema_version: 1
name: kiwi
description: Three-wheel omni base (a kiwi drive), wheels 120 deg apart
urdf:
  file: ../../robots/kiwi/urdf/kiwi.urdf.xacro
ros:
  distro: jazzy
  controller_name: kiwi_controller
hardware:
  profile: gazebo
  sim_gains: {kp: 40.0, kd: 0.8}
  motor_defaults: {transmission: 9.0, kp: 20.0, kd: 0.95}
  motors:
    front_wheel_joint: {id: 1, bus: 1}
    left_wheel_joint: {id: 2, bus: 1}
    right_wheel_joint: {id: 3, bus: 2}
wheels:
  # anticlockwise from the wheel on +x: the IK's row order
  drive: omnii
  joints: {FRONT: front_wheel_joint, LEFT: left_wheel_joint, RIGHT: right_wheel_joint}
  twist_limits: {x: 1.0, y: 1.0, z: 2.0}
publish:
  odometry: true
  performance: false
