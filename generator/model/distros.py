"""What differs between the ROS 2 distributions a package can be generated for, in one table.

The hardware plugin and Gazebo system plugin of each profile per distro are rows of
generator/model/hardware.py's PROFILES; everything else the generated bring-up depends on is here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class Distro:
    name: str
    # controller_manager's spawner (controller_manager/spawner.py of the distro's branch of
    # ros2_control) takes `--controller-type` (humble: sets `<controller>.type` on the
    # controller_manager, in every Humble release; jazzy removed the option). Both read
    # `type` from the controller's own section of a `--param-file` (humble since 2.46,
    # jazzy since 4.0: controller_manager_services.set_controller_parameters_from_param_files).
    spawner_type_option: bool
    clock_bridge: str  # ros_gz_bridge argument for /clock: gz.msgs (Harmonic) / ignition.msgs


DISTROS: Mapping[str, Distro] = {
    "humble": Distro("humble", True, "/clock@rosgraph_msgs/msg/Clock[ignition.msgs.Clock"),
    "jazzy": Distro("jazzy", False, "/clock@rosgraph_msgs/msg/Clock[gz.msgs.Clock"),
}
