# expect: 11:11 wheels.joints: does not have enough properties
# Two omni wheels cannot determine three twist components.
schema_version: 1
name: kiwi
urdf:
  file: ../../robots/kiwi/urdf/kiwi.urdf.xacro
hardware:
  profile: gazebo
wheels:
  drive: omni
  joints: {FRONT: front_wheel_joint, LEFT: left_wheel_joint}
