# expect: 12:19 publish.rates.joints_state: -1.0 is below the minimum 0
# expect: 13:5 publish.rates.odom_tf: unknown key 'odom_tf' under publish.rates; did you mean 'odom'?
# A negative topic rate, and a rate for the transform (it follows odometry.publish_rate).
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
ros:
  update_rate: 500
publish:
  rates:
    joints_state: -1.0
    odom_tf: 10
