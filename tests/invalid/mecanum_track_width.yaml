# expect: 10:3 wheels.track_width: 'track_width' does not apply when wheels.drive is 'mecanum'
# track_width belongs to differential drives.
schema_version: 1
name: omnicar
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
  track_width: 0.376
