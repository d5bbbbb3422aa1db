"""Stage 3 — the one frozen, typed model later stages read: the robot (robot), the drive
types as classes (drives), what its controller has (features: every feature decided once,
with its dependencies), the hardware profiles with their motor table rules as data
(hardware), what differs between the ROS 2 distributions (distros) and the controller's
ROS endpoints (endpoints).

May use: generator.base, generator.source.
"""
