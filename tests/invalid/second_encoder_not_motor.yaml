# expect: 9:33 second_encoder_joints[1]: 'LH_KFE' is not a motor joint (a wheel or an entry of joints); add 'LH_KFE' to joints
# expect: 9:41 second_encoder_joints[2]: 'LF_KNEE' is not a motor joint (a wheel or an entry of joints); did you mean 'LF_KFE'?
# Second encoders on joints the controller does not command.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE, LF_KFE]
second_encoder_joints: [LF_KFE, LH_KFE, LF_KNEE]
hardware: {profile: mock}
