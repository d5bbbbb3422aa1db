# expect: 10:15 hardware.interfaces: the pi3hat profile cannot drive the sim interface set: the pi3hat plugin runs every motor in moteus position mode: a controller of the sim interface set writes only velocity or effort and leaves the position command at 0 rad with the full KP gain
# The real plugin driving the sim interface set (position mode with full KP).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware:
  profile: pi3hat
  interfaces: sim
  motor_defaults: {transmission: 9.0, kp: 200.0, kd: 0.95}
  motors:
    LF_HAA: {id: 1, bus: 1}
