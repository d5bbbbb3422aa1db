# expect: 12:11 wheels.joints: the wheels cannot produce or observe the twist vy
# Four plain wheels of a skid-steer base declared as roller wheels whose contact rollers all
# lie along x (omni rollers, each along its rolling direction): no wheel sees vy.
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
hardware:
  profile: gazebo
wheels:
  drive: rollers
  joints: {LF: left_front_wheel_joint, LH: left_rear_wheel_joint, RF: right_front_wheel_joint,
           RH: right_rear_wheel_joint}
  roller_axes: {LF: 0, LH: 0, RF: 180, RH: 0}
  twist_limits: {x: 1.0, y: 1.0, z: 2.0}
