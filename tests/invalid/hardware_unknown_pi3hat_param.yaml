# expect: 9:27 hardware.pi3hat.main_timeout: unknown key 'main_timeout' under hardware.pi3hat
# A <hardware> param outside the plugin's closed set (its on_init throws for any other name).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  pi3hat: {timeout_ns: 0, main_timeout: 1000000}
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
