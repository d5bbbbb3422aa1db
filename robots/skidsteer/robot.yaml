# yaml-language-server: $schema=../../schemas/robot.schema.json
schema_version: 1
name: skidsteer
description: Four-wheel skid-steer base, two wheels per side
urdf:
  file: urdf/skidsteer.urdf.xacro
ros:
  distro: humble
  controller_name: skid_controller
hardware:
  mode: sim
  sim_gains: {kp: 40.0, kd: 0.8}
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint, left_rear_wheel_joint]
    RIGHT: [right_front_wheel_joint, right_rear_wheel_joint]
  twist_limits: {x: 1.2, z: 2.0}
safety:
  enabled: false  # a simulated base: no temperatures or voltages to watch
publish:
  odometry: true
  performance: false
