# expect: 8:10 urdf.args.feet-type: 'feet-type' is not allowed as a key here
# expect: 10:23 ros.messages.package: "Pi3hatMsgs" must be lower snake_case (letters, digits, single underscores), starting with a letter, e.g. my_robot
# A message package name with capitals and a dash in a xacro arg name.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
  args: {feet-type: mecanum}
ros:
  messages: {package: Pi3hatMsgs}
