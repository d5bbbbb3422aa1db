# yaml-language-server: $schema=../../schemas/robot.schema.json
schema_version: 1
name: quadruped
description: Mulinex legged quadruped, three joints per leg, no wheels
urdf:
  file: urdf/quadruped.urdf.xacro
hardware:
  profile: pi3hat
  motor_defaults:
    transmission: 9.0
    kp: 200.0
    kd: 0.95
    limits: {max_velocity: 10.0, max_effort: 15.0}
    second_encoder: {source: 1, transmission: 3.23076923}
  motors:
    LF_HAA: {id: 1, bus: 3}
    LF_HFE: {id: 2, bus: 3}
    LF_KFE: {id: 3, bus: 3, position_offset: 0.1059179}
    LH_HAA: {id: 4, bus: 1}
    LH_HFE: {id: 5, bus: 1}
    LH_KFE: {id: 6, bus: 1, position_offset: -0.1059179}
    RF_HAA: {id: 7, bus: 4}
    RF_HFE: {id: 8, bus: 4}
    RF_KFE: {id: 9, bus: 4, position_offset: -0.1059179}
    RH_HAA: {id: 10, bus: 2}
    RH_HFE: {id: 11, bus: 2}
    RH_KFE: {id: 12, bus: 2, position_offset: 0.1059179}
  distributors:
    dist_left: {id: 32}
    dist_right: {id: 33}
joints: [LF_HAA, LF_HFE, LF_KFE, LH_HAA, LH_HFE, LH_KFE, RF_HAA, RF_HFE, RF_KFE, RH_HAA, RH_HFE, RH_KFE]
second_encoder_joints: [LF_KFE, LH_KFE, RF_KFE, RH_KFE]
distributors: [dist_left, dist_right]
postures:
  homing:  # the seed's one-phase homing: measured -> qf in 3 s
    duration: 3.0
    joints: {LF_HAA: 0.0, LF_HFE: 0.6, LF_KFE: -1.2, LH_HAA: 0.0, LH_HFE: -0.6, LH_KFE: 1.2,
             RF_HAA: 0.0, RF_HFE: 0.6, RF_KFE: -1.2, RH_HAA: 0.0, RH_HFE: -0.6, RH_KFE: 1.2}
    profile: quintic
safety:
  critical_strategy: default_config  # fold the legs to the homing pose, then release
  default_config: {LF_HFE: 0.6, LF_KFE: -1.2, LH_HFE: -0.6, LH_KFE: 1.2, RF_HFE: 0.6, RF_KFE: -1.2, RH_HFE: -0.6, RH_KFE: 1.2}
