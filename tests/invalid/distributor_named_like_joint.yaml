# expect: 10:27 distributors[1]: distributor 'LF_HFE' has the name of a joint
# expect: 10:35 distributors[2]: distributor name 'dist__right' must not contain a double underscore (reserved in C++ and ROS names)
# expect: 10:48 distributors[3]: distributor name 'new' is a C++ or Python keyword (or a name the generated code uses)
# Distributor names that collide with a joint or are not identifiers.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HAA, LF_HFE]
distributors: [dist_left, LF_HFE, dist__right, new]
hardware: {profile: mock}
