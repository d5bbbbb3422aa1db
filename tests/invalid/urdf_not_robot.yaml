# expect: 6:9 urdf.file: cannot load 'urdf/notrobot.urdf': the root element is <model>, expected <robot>
# The XML root element is not <robot>.
schema_version: 1
name: broken
urdf:
  file: urdf/notrobot.urdf
