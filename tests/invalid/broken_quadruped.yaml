# expect: 12:106 joints[12]: 'LF_HFE' is listed more than once
# expect: 14:1 distributor_names: unknown key 'distributor_names' at the top level; did you mean 'distributors'?
# expect: 17:15 postures.homing.duration: 0 must be greater than 0
# A broken copy of robots/quadruped: a repeated joint, a misspelt key, a posture of zero seconds.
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
postures:
  homing:
    duration: 0
    joints: {LF_HFE: 0.6, LF_KFE: -1.2, LH_HFE: -0.6, LH_KFE: 1.2, RF_HFE: 0.6, RF_KFE: -1.2, RH_HFE: -0.6, RH_KFE: 1.2}
