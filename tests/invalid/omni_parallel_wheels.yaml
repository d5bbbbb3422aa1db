# expect: 11:11 wheels.joints: the wheels cannot produce or observe the twist vx
# Three omni wheels whose spin axes are all along x: none rolls along x.
schema_version: 1
name: kiwi
urdf:
  file: urdf/omni_parallel_wheels.urdf
hardware:
  profile: gazebo
wheels:
  drive: omni
  joints: {FRONT: front_wheel_joint, LEFT: left_wheel_joint, RIGHT: right_wheel_joint}
  twist_limits: {x: 1.0, y: 1.0, z: 2.0}
