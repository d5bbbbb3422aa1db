# expect: 9:3 wheels.joints: missing required key 'RH'; add `RH:` (a mecanum drive needs the wheel joints LF, LH, RF and RH (and LM, RM for a middle pair), one joint each)
# A mecanum drive with three wheels.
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
