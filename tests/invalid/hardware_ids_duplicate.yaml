# expect: 14:18 hardware.motors.LF_HFE.id: id 1 of motor LF_HFE is also the id of motor LF_HAA
# expect: 17:16 hardware.distributors.dist.id: id 3 of distributor dist is also the id of motor LF_KFE
# Two motors and a distributor sharing CAN ids (the plugin's id -> bus map refuses it on any bus).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE, LF_KFE]
distributors: [dist]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
    LF_HFE: {id: 1, bus: 2}
    LF_KFE: {id: 3, bus: 1}
  distributors:
    dist: {id: 3}
