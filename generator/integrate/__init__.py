"""Bringing a robot in: `new` (scaffold), `import-params` (migrate) and `import-hardware`
(hardware_import), and the writer of the robot.yaml they produce (description_view).

May use: generator.base, generator.source, generator.model, generator.kinematics.
"""
