"""Bringing a robot in: `new` (scaffold), `import-params` (migrate; ros2_controllers'
drive controllers: migrate_r2c) and `import-hardware`
(hardware_import), and the writer of the robot.yaml they produce (description_view).

May use: generator.base, generator.source, generator.model, generator.kinematics.
"""
