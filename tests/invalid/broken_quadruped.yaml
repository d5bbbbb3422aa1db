# expect: 12:106 joints[12]: 'LF_HFE' is listed more than once
# expect: 14:1 distributor_names: unknown key 'distributor_names' at the top level; did you mean 'distributors'?
# expect: 16:17 homing.phases[1]: 0 must be greater than 0
# A broken copy of robots/quadruped: a repeated joint, a misspelt key, a zero phase.
schema_version: 1
name: quadruped
description: Mulinex legged quadruped, three joints per leg, no wheels
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
hardware:
  mode: hardware
joints: [LF_HAA, LF_HFE, LF_KFE, LH_HAA, LH_HFE, LH_KFE, RF_HAA, RF_HFE, RF_KFE, RH_HAA, RH_HFE, RH_KFE, LF_HFE]
second_encoder_joints: [LF_KFE, LH_KFE, RF_KFE, RH_KFE]
distributor_names: [dist_left, dist_right]
homing:
  phases: [3.0, 0]
  joints:
    LF_HFE: {qf: 0.6}
    LF_KFE: {qf: -1.2}
    LH_HFE: {qf: -0.6}
    LH_KFE: {qf: 1.2}
    RF_HFE: {qf: 0.6}
    RF_KFE: {qf: -1.2}
    RH_HFE: {qf: -0.6}
    RH_KFE: {qf: 1.2}
