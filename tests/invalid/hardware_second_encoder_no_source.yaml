# expect: 8:25 second_encoder_joints[0]: second-encoder joint LF_KFE has no second_encoder source: set hardware.motors.LF_KFE.second_encoder (or motor_defaults.second_encoder): {source: 0|1|2, transmission: encoder turns per joint turn}
# A second-encoder joint whose encoder source is not given.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_KFE]
second_encoder_joints: [LF_KFE]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
    LF_KFE: {id: 2, bus: 1, second_encoder: {transmission: 3.23}}
