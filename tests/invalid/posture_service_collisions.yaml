# expect: 10:55 postures.up.service: service 'activate_srv' is one of the controller's own services (activate_srv, emergency_srv, set_wheel_mode, reset_odometry, set_odometry)
# expect: 12:3 postures.down: service 'down_srv' is already the service of posture 'sit'
# Posture services that collide with the controller's own and with each other.
schema_version: 1
name: quadruped
urdf:
  file: ../../robots/quadruped/urdf/quadruped.urdf.xacro
joints: [LF_HFE]
postures:
  up: {duration: 2.0, joints: {LF_HFE: 0.5}, service: activate_srv}
  sit: {duration: 2.0, joints: {LF_HFE: 0.0}, service: down_srv}
  down: {duration: 2.0, joints: {LF_HFE: -0.5}}
hardware: {profile: mock}
