# expect: 10:3 hardware.motor_defaults: every motor needs kd for the pi3hat profile
# expect: 13:5 hardware.motors.LF_HFE: motor LF_HFE needs bus for the pi3hat profile
# Motor entries without bus, shared defaults without kd.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0}
  motors:
    LF_HAA: {id: 1, bus: 1}
    LF_HFE: {id: 2}
