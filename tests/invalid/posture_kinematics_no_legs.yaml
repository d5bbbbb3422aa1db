# expect: 10:15 wheels.kinematics: no joint of `joints` moves a wheel
# wheels.kinematics: posture on a robot whose wheels no joint of `joints` moves.
schema_version: 1
name: omnicar
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  kinematics: posture
joints: []
hardware: {profile: mock}
