# expect: 8:23 ros.messages.package: the message package must not be named like the controller package 'quadruped_controller'
# The message package named like the controller package.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
ros:
  messages: {package: quadruped_controller}
