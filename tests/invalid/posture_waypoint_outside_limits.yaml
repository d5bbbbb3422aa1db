# expect: 13:26 postures.homing.waypoints[0].joints.LF_HAA: -0.9 is outside the URDF limits [-0.8, 0.8] of joint LF_HAA
# expect: 16:19 postures.homing.waypoints[1].joints.LF_HFE: -3 is outside the URDF limits [-2.1, 2.1] of joint LF_HFE
# Waypoints of a posture beyond the joint limits.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
postures:
  homing:
    waypoints:
      - duration: 1.0
        joints: {LF_HAA: -0.9, LF_HFE: 0.0}
      - duration: 1.0
        joints:
          LF_HFE: -3.0
    duration: 2.0
    joints: {LF_HFE: 0.5}
hardware: {profile: mock}
