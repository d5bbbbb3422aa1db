# yaml-language-server: $schema=../../schemas/robot.schema.json
schema_version: 1
name: omniquad
description: Mulinex quadruped with mecanum wheels on its feet
urdf:
  file: urdf/omniquad.urdf.xacro
  args: {feet: mecanum}
  packages: {mulinex_description: urdf/mulinex_description}
  base_link: base_link
ros:
  distro: jazzy
  controller_name: omni_controller
  messages: {package: pi3hat_moteus_int_msgs}
hardware:
  profile: pi3hat
  system_name: Pi3Hat
  pi3hat: {timeout_ns: 0, min_tx_wait_ns: 20000, rx_baseline_wait_ns: 200000, rx_extra_wait_ns: 20000, CPU_affinity: 1}
  motor_defaults:
    transmission: 9.0
    kp: 200.0
    kd: 0.95
    limits: {max_velocity: 10.0, max_effort: 15.0}
    second_encoder: {source: 1, transmission: 3.23076923}
  motors:
    LF_WHEEL_JNT: {id: 9, bus: 3, transmission: 15.0, kp: 5.0, kd: 0.025, limits: {max_velocity: 30.0, max_effort: 5.0}}
    LH_WHEEL_JNT: {id: 11, bus: 1, transmission: 15.0, kp: 5.0, kd: 0.025, limits: {max_velocity: 30.0, max_effort: 5.0}}
    RF_WHEEL_JNT: {id: 10, bus: 4, transmission: 15.0, kp: 5.0, kd: 0.025, limits: {max_velocity: 30.0, max_effort: 5.0}}
    RH_WHEEL_JNT: {id: 12, bus: 2, transmission: 15.0, kp: 5.0, kd: 0.025, limits: {max_velocity: 30.0, max_effort: 5.0}}
    LF_HFE: {id: 1, bus: 3}
    LF_KFE: {id: 2, bus: 3, position_offset: 0.1059179}
    LH_HFE: {id: 5, bus: 1}
    LH_KFE: {id: 6, bus: 1, position_offset: -0.1059179}
    RF_HFE: {id: 3, bus: 4}
    RF_KFE: {id: 4, bus: 4, position_offset: -0.1059179}
    RH_HFE: {id: 7, bus: 2}
    RH_KFE: {id: 8, bus: 2, position_offset: 0.1059179}
  distributors:
    dist_front: {id: 32}
    dist_rear: {id: 33}
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  mecanum_angle: 135.0
  kinematics: posture  # J(q) follows the legs (rest: lx 0.235, stand: 0.252)
  twist_limits: {x: 0.5, y: 0.5, z: 1.0}
joints: [LF_HFE, LF_KFE, LH_HFE, LH_KFE, RF_HFE, RF_KFE, RH_HFE, RH_KFE]
second_encoder_joints: [LF_KFE, LH_KFE, RF_KFE, RH_KFE]
distributors: [dist_front, dist_rear]
postures:
  rest:  # legs straight, then passive (omni_controller's rest)
    duration: 5.0
    joints: {LF_HFE: 0.0, LF_KFE: 0.0, LH_HFE: 0.0, LH_KFE: 0.0, RF_HFE: 0.0, RF_KFE: 0.0, RH_HFE: 0.0, RH_KFE: 0.0}
    end_kp_scale: 0.0
  stand:
    duration: 5.0
    joints: {LF_HFE: 0.5, LF_KFE: -1.1, LH_HFE: -0.5, LH_KFE: 1.1, RF_HFE: 0.5, RF_KFE: -1.1, RH_HFE: -0.5, RH_KFE: 1.1}
  homing:  # the seed's two-phase homing: measured -> qm (2 s) -> qf (3 s), wheels locked
    waypoints:
      - duration: 2.0
        joints: {LF_HFE: 0.3, LF_KFE: -0.6, LH_HFE: -0.3, LH_KFE: 0.6, RF_HFE: 0.3, RF_KFE: -0.6, RH_HFE: -0.3, RH_KFE: 0.6}
    duration: 3.0
    joints: {LF_HFE: 0.5, LF_KFE: -1.1, LH_HFE: -0.5, LH_KFE: 1.1, RF_HFE: 0.5, RF_KFE: -1.1, RH_HFE: -0.5, RH_KFE: 1.1}
    profile: quintic
    lock_wheels: true
command:
  input_frequency: 100
  best_effort_qos: true
  deadline_misses_to_inactive: 10
  joints_reference_timeout: 0.5
  wheels_reference_timeout: 0.5
safety:
  enabled: true
  critical_strategy: damping
  damping_duration: 3.0
  heartbeat_timeout: 1.0
publish:
  odometry: pose  # nav_msgs/Odometry with J(q) and the odom -> base_link transform
  performance: true
