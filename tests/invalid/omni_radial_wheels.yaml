# expect: 11:11 wheels.joints: the wheels cannot produce or observe the twist wz
# Three omni wheels turned by 90 deg: they all roll through the centre, none turns the base.
schema_version: 1
name: kiwi
urdf:
  file: urdf/omni_radial_wheels.urdf
hardware:
  profile: gazebo
wheels:
  drive: omni
  joints: {FRONT: front_wheel_joint, LEFT: left_wheel_joint, RIGHT: right_wheel_joint}
  twist_limits: {x: 1.0, y: 1.0, z: 2.0}
