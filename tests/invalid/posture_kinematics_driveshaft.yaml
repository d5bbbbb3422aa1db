# expect: 13:3 wheels.driveshaft: does not apply with kinematics: posture
# A constant driveshaft with posture kinematics: it would never be used.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  args: {feet: mecanum}
  packages: {mulinex_description: ../../robots/omniquad/urdf/mulinex_description}
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  kinematics: posture
  driveshaft: {x: 0.235, y: 0.188}
joints: [LF_HFE, LF_KFE, LH_HFE, LH_KFE, RF_HFE, RF_KFE, RH_HFE, RH_KFE]
hardware: {profile: mock}
