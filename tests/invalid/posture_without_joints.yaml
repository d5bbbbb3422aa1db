# expect: 13:3 postures.rest: posture 'rest' needs joints to move but the robot has none
# A posture on a robot without joints to move.
schema_version: 1
name: skidsteer
urdf:
  file: ../../robots/skidsteer/urdf/skidsteer.urdf.xacro
wheels:
  drive: differential
  joints:
    LEFT: [left_front_wheel_joint, left_rear_wheel_joint]
    RIGHT: [right_front_wheel_joint, right_rear_wheel_joint]
postures:
  rest: {duration: 2.0, joints: {left_front_wheel_joint: 0.0}}
hardware: {profile: mock}
