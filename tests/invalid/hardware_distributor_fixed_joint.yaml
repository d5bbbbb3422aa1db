# expect: 8:16 distributors[0]: distributor LF_FOOT_JNT is a fixed joint in the URDF, which ros2_control refuses for a <joint> of the tag ("Fixed joints do not make sense in ros2_control")
# A distributor named like a fixed URDF joint (ros2_control refuses fixed <joint>s).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
distributors: [LF_FOOT_JNT]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
  distributors:
    LF_FOOT_JNT: {id: 32}
