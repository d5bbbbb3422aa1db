# expect: 14:16 wheels.joints.LF: joint 'LF_FOOT_JNT' is fixed in the URDF; a wheel must be continuous
# expect: 14:33 wheels.joints.LH: joint 'LH_FOOT_JNT' is fixed in the URDF; a wheel must be continuous
# expect: 14:50 wheels.joints.RF: joint 'RF_FOOT_JNT' is fixed in the URDF; a wheel must be continuous
# expect: 14:67 wheels.joints.RH: joint 'RH_WHEEL_JNT' is not in the URDF
# With feet: point the wheels are fixed feet.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  args: {feet: point}
  packages: {mulinex_description: ../../robots/omniquad/urdf/mulinex_description}
wheels:
  drive: mecanum
  joints: {LF: LF_FOOT_JNT, LH: LH_FOOT_JNT, RF: RF_FOOT_JNT, RH: RH_WHEEL_JNT}
hardware: {profile: mock}
