# expect: 15:16 wheels.joints.RH: the URDF models no rollers on right_rear_wheel_joint; declare the axis of its contact roller as wheels.roller_axes.RH
# expect: 16:46 wheels.roller_axes.RX: RX is not a wheel of wheels.joints
# expect: 16:38 wheels.roller_axes.RF: lies within 6 deg of the wheel axis
# Roller wheels on a URDF without modelled rollers: every axis must be declared, for a wheel
# of wheels.joints, and not along the wheel axis (y here: 90 deg).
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
  roller_axes: {LF: 135, LH: 45, RF: 92, RX: 45}
