# expect: 8:21 wheels.nominal_posture.LF_FOOT_JNT: joint 'LF_FOOT_JNT' is fixed in the URDF
# A posture for a fixed joint.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
wheels:
  nominal_posture: {LF_FOOT_JNT: 0.0}
