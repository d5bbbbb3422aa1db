# expect: 15:5 wheels.nominal_posture.LF_KFEE: joint 'LF_KFEE' is not in the URDF; did you mean 'LF_KFE'?
# expect: 16:13 wheels.nominal_posture.LF_KFE: -2.7 is outside the URDF limits [-2.6, 2.6] of joint LF_KFE
# A posture naming an unknown joint, a fixed joint and a value beyond a limit.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  args: {feet: mecanum}
  packages: {mulinex_description: ../../robots/omniquad/urdf/mulinex_description}
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  nominal_posture:
    LF_HFE: 0.5
    LF_KFEE: -1.0
    LF_KFE: -2.7
joints: [LF_HFE, LF_KFE]
hardware: {profile: mock}
