# expect: 8:9 hardware.mode: "simulation" is not one of "hardware", "sim"; did you mean 'sim'?
# A hardware mode that does not exist.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
hardware:
  mode: simulation
