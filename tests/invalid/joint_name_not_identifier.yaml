# expect: 9:10 joints[0]: joint name 'class' is a C++ or Python keyword (or a name the generated code uses)
# expect: 9:17 joints[1]: joint name 'hip__pitch' must not contain a double underscore (reserved in C++ and ROS names)
# expect: 9:29 joints[2]: joint name 'wheel-left' must start with a letter and contain only letters, digits and underscores (it becomes a ROS interface name and a C++ identifier)
# URDF joint names that cannot become C++ identifiers.
schema_version: 1
name: bad_names
urdf:
  file: urdf/bad_joint_names.urdf
joints: [class, hip__pitch, wheel-left]
hardware: {profile: mock}
