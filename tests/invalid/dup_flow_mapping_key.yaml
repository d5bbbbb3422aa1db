# expect: 7:49 hardware.mode: duplicate key 'mode' (first defined at line 7, column 12, again at line 7, column 49); keep one of them
# A key twice in one flow mapping (same line: columns are given).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
hardware: {mode: hardware, system_name: Pi3Hat, mode: sim}
