# expect: 12:12 wheels.joints.LEFT[0]: spin axis of wheel_left_joint tilted 0.62° from +-y by rpy -1.56 of wheel_left_joint (2 wheels tilted): the contact moves 356 µm sideways; beyond wheels.angle_tolerance (0.5°)
# A vendor-style differential base whose wheel joints write -pi/2 as -1.56: the spin axes are
# tilted beyond wheels.angle_tolerance (-1.57 is within it and only a warning).
schema_version: 1
name: tilted
urdf:
  file: urdf/tilted_wheels.urdf
  base_link: base_link
wheels:
  drive: differential
  joints:
    LEFT: [wheel_left_joint]
    RIGHT: [wheel_right_joint]
  twist_limits: {x: 0.22, y: 0.0, z: 2.84}
hardware: {profile: mock}
