# expect: 27:25 second_encoder_joints[0]: 'LF_KNEE' is not a motor joint (a wheel or an entry of joints); did you mean 'LF_KFE'?
# expect: 32:27 homing.joints.LF_HFE.qf: 2.5 is outside the URDF limits [-2.1, 2.1] of joint LF_HFE
# expect: 39:18 homing.joints.RH_KFE.qm: 2.7 is outside the URDF limits [-2.6, 2.6] of joint RH_KFE
# A broken copy of robots/omniquad: homing targets beyond the limits, a second encoder on an unknown joint.
schema_version: 1
name: omniquad
description: Mulinex quadruped with mecanum wheels on its feet
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  args: {feet: mecanum}
  packages: {mulinex_description: ../../robots/omniquad/urdf/mulinex_description}
  base_link: base_link
ros:
  distro: jazzy
  controller_name: omni_controller
  messages: {package: pi3hat_moteus_int_msgs}
hardware:
  mode: hardware
  system_name: Pi3Hat
  plugin: pi3hat_hw_interface/Pi3HatHardwareInterface
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  mecanum_angle: 135.0
  twist_limits: {x: 0.5, y: 0.5, z: 1.0}
joints: [LF_HFE, LF_KFE, LH_HFE, LH_KFE, RF_HFE, RF_KFE, RH_HFE, RH_KFE]
second_encoder_joints: [LF_KNEE, LH_KFE, RF_KFE, RH_KFE]
distributors: [dist_front, dist_rear]
homing:
  phases: [2.0, 3.0]
  joints:
    LF_HFE: {qm: 0.3, qf: 2.5}
    LF_KFE: {qm: -0.6, qf: -1.1}
    LH_HFE: {qm: -0.3, qf: -0.5}
    LH_KFE: {qm: 0.6, qf: 1.1}
    RF_HFE: {qm: 0.3, qf: 0.5}
    RF_KFE: {qm: -0.6, qf: -1.1}
    RH_HFE: {qm: -0.3, qf: -0.5}
    RH_KFE: {qm: 2.7, qf: 1.1}
command:
  input_frequency: 100
  best_effort_qos: true
  deadline_misses_to_inactive: 10
publish:
  odometry: false
  performance: true
