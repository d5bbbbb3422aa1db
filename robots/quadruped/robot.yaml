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
homing:
  phases: [3.0]
  joints:
    LF_HFE: {qf: 0.6}
    LF_KFE: {qf: -1.2}
    LH_HFE: {qf: -0.6}
    LH_KFE: {qf: 1.2}
    RF_HFE: {qf: 0.6}
    RF_KFE: {qf: -1.2}
    RH_HFE: {qf: -0.6}
    RH_KFE: {qf: 1.2}
