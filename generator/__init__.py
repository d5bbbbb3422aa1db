"""mulinex-gen: tailored ros2_control controllers generated from a robot description."""

__version__ = "0.1.0"
