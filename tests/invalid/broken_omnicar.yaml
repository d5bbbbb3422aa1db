# expect: 20:24 hardware.motors.LH_WHEEL_JNT.id: id 1 of motor LH_WHEEL_JNT is also the id of motor LF_WHEEL_JNT
# expect: 23:3 hardware.distributors: distributor LH_WHEEL_JNT needs its CAN id for the pi3hat profile: hardware.distributors.LH_WHEEL_JNT: {id: ...} (mjbots power_dist ships with id 32)
# expect: 27:52 wheels.joints.RF: joint 'RF_WHEL_JNT' is not in the URDF
# expect: 32:27 distributors[1]: distributor 'LH_WHEEL_JNT' has the name of a joint
# A broken copy of robots/omnicar: a misspelt wheel joint, a distributor named like a wheel (and without an id), two motors with one id.
schema_version: 1
name: omnicar
description: Mulinex mecanum car (modelled rollers, right wheels mirrored)
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
ros:
  distro: jazzy
  controller_name: omni_controller
hardware:
  profile: pi3hat
  system_name: Pi3Hat
  motor_defaults: {transmission: 9.0, kp: 20.0, kd: 0.95}
  motors:
    LF_WHEEL_JNT: {id: 1, bus: 3}
    LH_WHEEL_JNT: {id: 1, bus: 1}
    RF_WHEEL_JNT: {id: 2, bus: 4}
    RH_WHEEL_JNT: {id: 3, bus: 2}
  distributors:
    dist_main: {id: 32}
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
