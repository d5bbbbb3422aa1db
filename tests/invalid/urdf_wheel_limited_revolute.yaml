# expect: 11:16 wheels.joints.LF: wheel joint 'LF_HFE' is revolute with limits [-2.1, 2.1] rad, so it turns at most 4.2 rad (0.668 turns) before its limits stop it (ros2_control's joint limiter reads them from the URDF, simulators enforce them); a driven wheel turns without end and a URDF revolute joint is always bounded: make it type="continuous" in the URDF (its <limit effort velocity> stays, lower/upper go)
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
