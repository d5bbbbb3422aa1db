# expect: 8:3 wheels.radius: 'radius' does not apply when wheels.drive is 'none'
# Geometry without a drive.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
wheels:
  radius: 0.05
