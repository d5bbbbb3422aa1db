# expect: 12:11 ros.distro: "humbel" is not one of "jazzy", "humble"
# expect: 15:3 hardware.mode: hardware.mode was replaced by hardware.profile: write `profile: pi3hat` for `mode: hardware` (and fill hardware.motors), `profile: gazebo` for `mode: sim` (or `profile: mock` with `interfaces: sim`)
# expect: 28:29 wheels.twist_limits.z: -1.5 is below the minimum 0
# expect: 29:3 wheels.driveshaft: 'driveshaft' does not apply when wheels.drive is 'differential'
# A broken copy of robots/skidsteer (in the old format): a misspelt distro, a mecanum key, a negative limit, the retired hardware.mode.
schema_version: 1
name: skidsteer
description: Four-wheel skid-steer base, two wheels per side
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
ros:
  distro: humbel
  controller_name: skid_controller
hardware:
  mode: sim
  sim_gains: {kp: 40.0, kd: 0.8}
  motor_defaults: {transmission: 9.0, kp: 20.0, kd: 0.95}
  motors:
    left_front_wheel_joint: {id: 1, bus: 1}
    left_rear_wheel_joint: {id: 2, bus: 1}
    right_front_wheel_joint: {id: 3, bus: 2}
    right_rear_wheel_joint: {id: 4, bus: 2}
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint, left_rear_wheel_joint]
    RIGHT: [right_front_wheel_joint, right_rear_wheel_joint]
  twist_limits: {x: 1.2, z: -1.5}
  driveshaft: {x: 0.235, y: 0.175}
publish:
  odometry: true
  performance: false
