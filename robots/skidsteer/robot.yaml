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
  profile: gazebo
  sim_gains: {kp: 40.0, kd: 0.8}
  motor_defaults: {transmission: 9.0, kp: 20.0, kd: 0.95}
  motors:
    left_front_wheel_joint: {id: 1, bus: 1}
    left_rear_wheel_joint: {id: 2, bus: 1}
    right_front_wheel_joint: {id: 3, bus: 2}
    right_rear_wheel_joint: {id: 4, bus: 2}
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint, left_rear_wheel_joint]
    RIGHT: [right_front_wheel_joint, right_rear_wheel_joint]
  twist_limits: {x: 1.2, z: 2.0}
  motion_limits:  # rate and jerk of the twist per axis (0 or left out: not limited)
    x: {acceleration: 1.5, deceleration: 3.0, jerk: 20.0}
    z: {acceleration: 4.0, deceleration: 8.0}
safety:
  enabled: false  # a simulated base: no temperatures or voltages to watch
publish:
  odometry: true
  performance: false
