# expect: 12:70 wheels.joints.RH: joint 'LH_WHEEL_JNT' is already used at wheels.joints.LH; a joint has one role: remove one of them
# expect: 13:18 joints[1]: joint 'LF_WHEEL_JNT' is already used at wheels.joints.LF; a joint has one role: remove one of them
# A joint that is both a wheel and a joint, and a wheel used twice.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  args: {feet: mecanum}
  packages: {mulinex_description: ../../robots/omniquad/urdf/mulinex_description}
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: LH_WHEEL_JNT}
joints: [LF_HFE, LF_WHEEL_JNT]
hardware: {profile: mock}
