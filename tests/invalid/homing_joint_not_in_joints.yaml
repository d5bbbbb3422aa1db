# expect: 13:5 homing.joints.LF_KFE: 'LF_KFE' is not in joints; homing applies to the joints listed under `joints`; add 'LF_KFE' to joints
# expect: 14:5 homing.joints.LF_HFX: 'LF_HFX' is not in joints; homing applies to the joints listed under `joints`; did you mean 'LF_HFE'?
# Homing targets for joints that are not commanded.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
homing:
  phases: [3.0]
  joints:
    LF_HFE: {qf: 0.6}
    LF_KFE: {qf: -1.2}
    LF_HFX: {qf: 0.1}
hardware: {profile: mock}
