# expect: 32:21 wheels.roller_axes.L1: 45 deg is 90 deg from the axis of the contact roller modelled in the URDF (135 deg
# expect: 32:29 wheels.roller_axes.L9: L9 is not a wheel of wheels.joints
# A broken copy of robots/octocar: roller axes declared for a wheel it does not have and
# against the modelled rollers of L1.
schema_version: 1
name: octocar
description: Eight-wheel mecanum platform (modelled rollers, wheels off a rectangle, two wheel sizes)
urdf:
  file: ../../robots/octocar/urdf/octocar.urdf.xacro
ros:
  distro: jazzy
  controller_name: octocar_controller
hardware:
  profile: gazebo
  sim_gains: {kp: 40.0, kd: 0.8}
  motor_defaults: {transmission: 9.0, kp: 20.0, kd: 0.95}
  motors:
    L1_WHEEL_JNT: {id: 1, bus: 1}
    L2_WHEEL_JNT: {id: 2, bus: 1}
    L3_WHEEL_JNT: {id: 3, bus: 1}
    L4_WHEEL_JNT: {id: 4, bus: 1}
    R1_WHEEL_JNT: {id: 5, bus: 2}
    R2_WHEEL_JNT: {id: 6, bus: 2}
    R3_WHEEL_JNT: {id: 7, bus: 2}
    R4_WHEEL_JNT: {id: 8, bus: 2}
wheels:
  drive: rollers
  # named wheels in the IK's row order; each wheel's position, radius and contact roller are
  # the URDF's (its modelled rollers)
  joints: {L1: L1_WHEEL_JNT, L2: L2_WHEEL_JNT, L3: L3_WHEEL_JNT, L4: L4_WHEEL_JNT,
           R1: R1_WHEEL_JNT, R2: R2_WHEEL_JNT, R3: R3_WHEEL_JNT, R4: R4_WHEEL_JNT}
  roller_axes: {L1: 45, L9: 135}
  twist_limits: {x: 1.0, y: 0.8, z: 1.2}
safety:
  enabled: false  # a simulated base: no temperatures or voltages to watch
publish:
  odometry: true
  performance: false
