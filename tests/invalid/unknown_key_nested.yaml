# expect: 8:3 urdf.base_lnk: unknown key 'base_lnk' under urdf; did you mean 'base_link'?
# expect: 12:5 postures.stand.duraton: unknown key 'duraton' under postures.stand; did you mean 'duration'?
# Misspelt keys below urdf and a posture.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
  base_lnk: base_link
joints: [LF_HFE]
postures:
  stand:
    duraton: 3.0
    duration: 3.0
    joints: {LF_HFE: 0.5}
