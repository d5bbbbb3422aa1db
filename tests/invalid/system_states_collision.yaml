# expect: 8:16 distributors[0]: 'Pi3Hat' is the name the pi3hat plugin exports its system states under (Pi3Hat/validity_loss, Pi3Hat/cycle_duration)
# A distributor named like the pi3hat plugin's system states (Pi3Hat/...).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
distributors: [Pi3Hat]
hardware: {profile: mock}
