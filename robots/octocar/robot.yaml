# yaml-language-server: $schema=../../schemas/robot.schema.json
schema_version: 1
name: octocar
description: Eight-wheel mecanum platform (modelled rollers, wheels off a rectangle, two wheel sizes)
urdf:
  file: urdf/octocar.urdf.xacro
ros:
  distro: jazzy
  controller_name: octocar_controller
hardware:
  profile: gazebo
  sim_gains: {kp: 40.0, kd: 0.8}
  motor_defaults: {transmission: 9.0, kp: 20.0, kd: 0.95}
  motors:
    L1_WHEEL_JNT: {id: 1, bus: 1}
    L2_WHEEL_JNT: {id: 2, bus: 1}
    L3_WHEEL_JNT: {id: 3, bus: 1}
    L4_WHEEL_JNT: {id: 4, bus: 1}
    R1_WHEEL_JNT: {id: 5, bus: 2}
    R2_WHEEL_JNT: {id: 6, bus: 2}
    R3_WHEEL_JNT: {id: 7, bus: 2}
    R4_WHEEL_JNT: {id: 8, bus: 2}
wheels:
  drive: rollers
  # named wheels in the IK's row order; each wheel's position, radius and contact roller are
  # the URDF's (its modelled rollers)
  joints: {L1: L1_WHEEL_JNT, L2: L2_WHEEL_JNT, L3: L3_WHEEL_JNT, L4: L4_WHEEL_JNT,
           R1: R1_WHEEL_JNT, R2: R2_WHEEL_JNT, R3: R3_WHEEL_JNT, R4: R4_WHEEL_JNT}
  twist_limits: {x: 1.0, y: 0.8, z: 1.2}
safety:
  enabled: false  # a simulated base: no temperatures or voltages to watch
publish:
  odometry: true
  performance: false
