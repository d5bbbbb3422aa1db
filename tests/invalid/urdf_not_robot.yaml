# expect: urdf/notrobot.urdf:3:1 model[x]: the root element is <model>, expected <robot>
# The XML root element is not <robot>.
schema_version: 1
name: broken
urdf:
  file: urdf/notrobot.urdf
