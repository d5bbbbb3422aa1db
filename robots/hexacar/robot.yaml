# yaml-language-server: $schema=../../schemas/robot.schema.json
schema_version: 1
name: hexacar
description: Six-wheel mecanum platform (modelled rollers, a middle pair LM/RM)
urdf:
  file: urdf/hexacar.urdf.xacro
ros:
  distro: jazzy
  controller_name: hexacar_controller
hardware:
  profile: gazebo
  sim_gains: {kp: 40.0, kd: 0.8}
  motor_defaults: {transmission: 9.0, kp: 20.0, kd: 0.95}
  motors:
    LF_WHEEL_JNT: {id: 1, bus: 1}
    LM_WHEEL_JNT: {id: 2, bus: 1}
    LH_WHEEL_JNT: {id: 3, bus: 1}
    RF_WHEEL_JNT: {id: 4, bus: 2}
    RM_WHEEL_JNT: {id: 5, bus: 2}
    RH_WHEEL_JNT: {id: 6, bus: 2}
wheels:
  drive: mecanum
  # the IK's row order is the drive's: LF, LM, LH, RF, RM, RH (wheel_joints.<POS>)
  joints: {LF: LF_WHEEL_JNT, LM: LM_WHEEL_JNT, LH: LH_WHEEL_JNT,
           RF: RF_WHEEL_JNT, RM: RM_WHEEL_JNT, RH: RH_WHEEL_JNT}
  twist_limits: {x: 1.0, y: 0.8, z: 1.5}
safety:
  enabled: false  # a simulated base: no temperatures or voltages to watch
publish:
  odometry: true
  performance: false
