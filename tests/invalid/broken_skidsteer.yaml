# expect: 11:11 ros.distro: "humbel" is not one of "jazzy", "humble"; did you mean 'humble'?
# expect: 21:29 wheels.twist_limits.z: -1.5 is below the minimum 0
# expect: 22:3 wheels.driveshaft: 'driveshaft' does not apply when wheels.drive is 'differential'
# A broken copy of robots/skidsteer: a misspelt distro, a mecanum key, a negative limit.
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
