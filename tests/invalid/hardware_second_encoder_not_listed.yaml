# expect: 11:29 hardware.motors.LF_HAA.second_encoder: LF_HAA is not in second_encoder_joints
# Second-encoder settings on a joint that is not in second_encoder_joints.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1, second_encoder: {source: 1, transmission: 3.23}}
