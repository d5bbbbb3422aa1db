# expect: 10:9 wheels.joints.LF: expected a string, got a list
# Mecanum positions take one joint, not a list.
schema_version: 1
name: omnicar
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
wheels:
  drive: mecanum
  joints:
    LF: [LF_WHEEL_JNT]
    LH: LH_WHEEL_JNT
    RF: RF_WHEEL_JNT
    RH: RH_WHEEL_JNT
