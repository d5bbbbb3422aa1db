# expect: 12:28 safety.temp_critical_threshold: 55 degC is not above temp_warning_threshold (60 degC)
# expect: 15:13 safety.default_config.LF_HFE: 3.5 is outside the URDF limits [-2.1, 2.1] of joint LF_HFE
# expect: 16:5 safety.default_config.LF_HAA: 'LF_HAA' is not in joints
# Safety thresholds in the wrong order, default_config targets that are no joint or out of range.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE, LF_KFE]
safety:
  temp_warning_threshold: 60.0
  temp_critical_threshold: 55.0
  critical_strategy: default_config
  default_config:
    LF_HFE: 3.5
    LF_HAA: 0.0
hardware: {profile: mock}
