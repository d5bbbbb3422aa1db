# expect: 7:1 wheels: missing required key 'joints'; add `joints:` (a mecanum drive needs the wheel joints LF, LH, RF and RH (and LM, RM for a middle pair), one joint each)
# A mecanum drive without wheel joints.
schema_version: 1
name: omnicar
urdf:
  file: ../../robots/omnicar/urdf/omnicar.urdf.xacro
wheels:
  drive: mecanum
  radius: 0.05
