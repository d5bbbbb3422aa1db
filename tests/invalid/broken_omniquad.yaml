# expect: 27:25 second_encoder_joints[0]: 'LF_KNEE' is not a motor joint (a wheel or an entry of joints); did you mean 'LF_KFE'?
# expect: 32:22 postures.stand.joints.LF_HFE: 2.5 is outside the URDF limits [-2.1, 2.1] of joint LF_HFE
# expect: 36:121 postures.homing.waypoints[0].joints.RH_KFE: 2.7 is outside the URDF limits [-2.6, 2.6] of joint RH_KFE
# A broken copy of robots/omniquad: posture targets beyond the limits, a second encoder on an unknown joint.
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
postures:
  stand:
    duration: 5.0
    joints: {LF_HFE: 2.5, LF_KFE: -1.1, LH_HFE: -0.5, LH_KFE: 1.1, RF_HFE: 0.5, RF_KFE: -1.1, RH_HFE: -0.5, RH_KFE: 1.1}
  homing:
    waypoints:
      - duration: 2.0
        joints: {LF_HFE: 0.3, LF_KFE: -0.6, LH_HFE: -0.3, LH_KFE: 0.6, RF_HFE: 0.3, RF_KFE: -0.6, RH_HFE: -0.3, RH_KFE: 2.7}
    duration: 3.0
    joints: {LF_HFE: 0.5, LF_KFE: -1.1, LH_HFE: -0.5, LH_KFE: 1.1, RF_HFE: 0.5, RF_KFE: -1.1, RH_HFE: -0.5, RH_KFE: 1.1}
command:
  input_frequency: 100
  best_effort_qos: true
  deadline_misses_to_inactive: 10
publish:
  odometry: false
  performance: true
