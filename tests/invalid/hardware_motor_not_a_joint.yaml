# expect: 12:5 hardware.motors.LF_HEF: 'LF_HEF' is not a motor joint (a wheel or an entry of joints)
# A motor entry for a joint that is not commanded.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
    LF_HEF: {id: 2, bus: 1}
