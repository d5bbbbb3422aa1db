# expect: 11:15 hardware.interfaces: the gazebo profile cannot provide 9 interface(s) the pi3hat interface set claims: LF_HAA/kp_scale_value, LF_HAA/kd_scale_value, LF_HAA/temperature, LF_HAA/q_current, LF_HAA/package_loss, LF_HAA_second_encoder/position and 3 more (its plugin exports only position, velocity, effort commands and states of joints)
# Gazebo asked for the pi3hat interface set, which it cannot provide.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
second_encoder_joints: [LF_HAA]
hardware:
  profile: gazebo
  interfaces: pi3hat
