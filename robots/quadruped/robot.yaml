# yaml-language-server: $schema=../../schemas/robot.schema.json
schema_version: 1
name: quadruped
description: Mulinex legged quadruped, three joints per leg, no wheels
urdf:
  file: urdf/quadruped.urdf.xacro
hardware:
  mode: hardware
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
