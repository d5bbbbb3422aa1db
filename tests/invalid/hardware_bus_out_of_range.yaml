# expect: 11:26 hardware.motors.LF_HAA.bus: 6 is above the maximum 5
# A pi3hat has CAN buses 1 to 5.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 6}
