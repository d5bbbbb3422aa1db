# expect: 4:1 hardware: every motor needs transmission, kp, kd for the pi3hat profile
# expect: 4:1 hardware: the pi3hat profile needs the id and bus of every motor
# The pi3hat profile (the default) without a motor table.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
