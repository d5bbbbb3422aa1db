# expect: 7:18 joints[1]: joint 'LF_HFF' is not in the URDF; did you mean 'LF_HFE'?
# A misspelt joint name.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFF, LF_KFE]
hardware: {profile: mock}
