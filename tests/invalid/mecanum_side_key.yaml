# expect: 14:5 wheels.joints.LEFT: 'LEFT' is not allowed as a key here; use one of LF, LM, LH, RF, RM, RH; did you mean 'LF'?
# A differential side used in a mecanum drive.
schema_version: 1
name: omnicar
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
wheels:
  drive: mecanum
  joints:
    LF: LF_WHEEL_JNT
    LH: LH_WHEEL_JNT
    RF: RF_WHEEL_JNT
    RH: RH_WHEEL_JNT
    LEFT: LF_WHEEL_JNT
