"""Stage 3 — the one frozen, typed model later stages read: the robot (robot) and the
hardware profiles with their motor table rules as data (hardware).

May use: generator.base, generator.source.
"""
