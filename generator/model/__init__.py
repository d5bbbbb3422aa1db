"""Stage 3 — the one frozen, typed model later stages read: the robot (robot), the drive
types as classes (drives), what its controller has (features: every feature decided once,
with its dependencies), the hardware profiles with their motor table rules as data
(hardware), what each interface is for and hence what is claimed (interface_use), what
differs between the ROS 2 distributions (distros), the controller's ROS endpoints
(endpoints), the reference interfaces a chainable controller exports (chaining), the rate
and jerk limits of the twist (motion_limits) and what happens at a wheel's velocity limit
(wheel_saturation).

May use: generator.base, generator.source.
"""
