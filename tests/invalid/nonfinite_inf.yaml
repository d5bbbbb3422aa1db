# expect: 9:21 wheels.twist_limits.x: .inf is not a finite number
# expect: 9:38 wheels.twist_limits.z: -.Inf is not a finite number
# Infinite limits.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
wheels:
  twist_limits: {x: .inf, y: 0.5, z: -.Inf}
