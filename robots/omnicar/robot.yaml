# yaml-language-server: $schema=../../schemas/robot.schema.json
schema_version: 1
name: omnicar
description: Mulinex mecanum car (modelled rollers, right wheels mirrored)
urdf:
  file: urdf/omnicar.urdf.xacro
ros:
  distro: jazzy
  controller_name: omni_controller
hardware:
  profile: pi3hat
  system_name: Pi3Hat
  motor_defaults: {transmission: 9.0, kp: 20.0, kd: 0.95}
  motors:
    LF_WHEEL_JNT: {id: 1, bus: 3}
    LH_WHEEL_JNT: {id: 4, bus: 1}
    RF_WHEEL_JNT: {id: 2, bus: 4}
    RH_WHEEL_JNT: {id: 3, bus: 2}
  distributors:
    dist_main: {id: 32}
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  radius: 0.05
  driveshaft: {x: 0.235, y: 0.188}
  mecanum_angle: 135.0
  twist_limits: {x: 1.0, y: 0.8, z: 1.5}
  twist_filter: {enabled: true, cutoff_frequency: 1.2}  # as docker_nuc_mulinex's omnicar_sim
distributors: [dist_main]
publish:
  odometry: pose  # nav_msgs/Odometry and the odom -> base_link transform
  performance: true
command: {chainable: true}  # a ChainableControllerInterface: a preceding controller can drive it
