# expect: 23:13 postures.narrow.joints: the wheels are ill-conditioned at this target: conditioning 0 < 0.01
# Wheels on lateral slides: the narrow target puts both wheels at y = 0 (no yaw authority).
schema_version: 1
name: sliding_wheels
urdf:
  file: urdf/sliding_wheels.urdf
wheels:
  drive: differential
  joints: {LEFT: [LEFT_WHEEL_JNT], RIGHT: [RIGHT_WHEEL_JNT]}
  kinematics: posture
  twist_limits: {x: 0.5, y: 0.0, z: 1.0}
joints: [LEFT_SLIDE, RIGHT_SLIDE]
hardware: {profile: mock}
postures:
  wide:
    duration: 2.0
    joints: {LEFT_SLIDE: 0.1, RIGHT_SLIDE: 0.1}
  narrow:
    duration: 2.0
    waypoints:
      - duration: 1.0
        joints: {LEFT_SLIDE: -0.1, RIGHT_SLIDE: -0.1}
    joints: {LEFT_SLIDE: -0.2, RIGHT_SLIDE: -0.2}
