# expect: 17:52 wheels.joints.RF: joint 'RF_WHEL_JNT' is not in the URDF; did you mean 'RF_WHEEL_JNT'?
# expect: 22:27 distributors[1]: distributor 'LH_WHEEL_JNT' has the name of a joint
# A broken copy of robots/omnicar: a misspelt wheel joint, a distributor named like a wheel.
schema_version: 1
name: omnicar
description: Mulinex mecanum car (modelled rollers, right wheels mirrored)
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
ros:
  distro: jazzy
  controller_name: omni_controller
hardware:
  mode: hardware
  system_name: Pi3Hat
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEL_JNT, RH: RH_WHEEL_JNT}
  radius: 0.05
  driveshaft: {x: 0.235, y: 0.188}
  mecanum_angle: 135.0
  twist_limits: {x: 1.0, y: 0.8, z: 1.5}
distributors: [dist_main, LH_WHEEL_JNT]
publish:
  odometry: true
  performance: true
