# expect: urdf/xacro_markup.urdf:19:50 -: xacro failed: name 'wheel_radius' is not defined
# A file named .urdf that holds xacro markup (the xacro namespace, ${...}) is expanded with
# xacro like a .xacro file: here its property is undefined.
schema_version: 1
name: markup
urdf:
  file: urdf/xacro_markup.urdf
wheels:
  drive: differential
  joints: {LEFT: [wheel_left_joint], RIGHT: [wheel_right_joint]}
