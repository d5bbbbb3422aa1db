# expect: 8:10 wheels.drive: "mecanum_" is not one of "mecanum", "differential", "omni", "rollers", "none"; did you mean 'mecanum'?
# A misspelt drive (and no follow-up errors about keys of the drive).
schema_version: 1
name: omnicar
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
wheels:
  drive: mecanum_
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  radius: 0.05
  mecanum_angle: 135.0
