# expect: 10:3 hardware.motors: the pi3hat profile needs the id and bus of every motor
# A misspelt motor entry: LF_HFE gets no id or bus (the entry LF_HEF is not a motor).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
    LF_HEF: {id: 2, bus: 1}
