# expect: 11:16 wheels.joints.LF: wheel joint 'LF_HFE' is revolute with limits [-2.1, 2.1]; a wheel must spin freely: make it continuous in the URDF
# A limited leg joint used as a wheel.
schema_version: 1
name: omniquad
urdf:
  file: ../../robots/omniquad/urdf/omniquad.urdf.xacro
  args: {feet: mecanum}
  packages: {mulinex_description: ../../robots/omniquad/urdf/mulinex_description}
wheels:
  drive: mecanum
  joints: {LF: LF_HFE, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
hardware: {profile: mock}
