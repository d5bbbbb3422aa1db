# expect: 11:5 homing.joints.lift: the default qf = 0 is outside the URDF limits [0.2, 1.5] of joint lift; set qf
# The default qf = 0 is outside limits that exclude 0.
schema_version: 1
name: arm
urdf:
  file: urdf/offset_limits.urdf
joints: [lift]
homing:
  phases: [2.0]
  joints:
    lift: {qi: 0.5}
hardware: {profile: mock}
