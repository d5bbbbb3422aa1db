# expect: 9:20 hardware.motor_defaults.id: ids are unique per motor
# An id in the shared defaults.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  motor_defaults: {id: 1, transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {bus: 1}
