# expect: 10:18 wheels.mecanum_angle: 5.9 is below the minimum 6; use a value in range
# A roller angle the controller's mecanum_angle parameter (bounds 6 to 174) would refuse at startup.
schema_version: 1
name: omnicar
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  mecanum_angle: 5.9
