# expect: 4:7 name: 'class' is a C++ or Python keyword
# A robot name that is a C++ keyword (the schema pattern allows it).
schema_version: 1
name: class
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA]
hardware: {profile: mock}
