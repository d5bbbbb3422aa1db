# expect: 10:15 wheels.kinematics: "legs" is not one of "fixed", "posture"
# An unknown wheel kinematics mode.
schema_version: 1
name: omnicar
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  kinematics: legs
joints: []
hardware: {profile: mock}
