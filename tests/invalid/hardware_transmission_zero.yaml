# expect: 9:34 hardware.motor_defaults.transmission: a transmission of 0: the plugin divides by it (actuator_trasmission)
# A transmission of 0 in the shared defaults (the plugin divides by it).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
hardware:
  motor_defaults: {transmission: 0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
    LF_HFE: {id: 2, bus: 1, transmission: 9.0}
