# expect: 7:18 joints[1]: joint 'LF_FOOT_JNT' is fixed in the URDF; a joint must be revolute, continuous or prismatic
# A fixed joint cannot be commanded.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE, LF_FOOT_JNT]
hardware: {profile: mock}
