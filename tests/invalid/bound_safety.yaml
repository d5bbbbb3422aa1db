# expect: 11:23 safety.ema_window_samples: 0 is below the minimum 1
# expect: 12:22 safety.critical_strategy: "sit" is not one of "damping", "default_config", "stop"
# expect: 13:21 safety.damping_duration: 0 must be greater than 0
# A moving average of zero samples (alpha = 2) and a strategy that does not exist.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
safety:
  ema_window_samples: 0
  critical_strategy: sit
  damping_duration: 0
