# expect: 9:16 ros.update_rate: 20000 is above the maximum 10000
# expect: 11:19 hardware.sim_gains.kp: -1.0 is below the minimum 0
# An update rate above 10 kHz and negative sim gains.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
ros:
  update_rate: 20000
hardware:
  sim_gains: {kp: -1.0, kd: 0.5}
