"""How far the generated controller package builds with the ROS 2 core from PyPI.

rclcpp and ros2_control are not published on PyPI. The generated CMakeLists finds its
dependencies layer by layer (interfaces, client library, ros2_control), so configuring it
against the PyPI prefix plus the built message package must find every interface package
PyPI serves and stop, with CMake's own message, exactly at the first package it does not
serve: rclcpp, or before it an interface package of an enabled endpoint that has no wheel
(tf2_msgs and control_msgs of the pose odometry). Nothing is stubbed.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import pytest
from ros2build import GENERATED, REPO_ROOT, prefix_env, ros2env, run_step

pytestmark = pytest.mark.ros2

ROBOTS = sorted(p.parent.name for p in (REPO_ROOT / "robots").glob("*/robot.yaml"))


def interface_packages(package: Path) -> list[str]:
    """The first layer of THIS_PACKAGE_DEPENDS: every package listed before rclcpp (the
    interfaces of the controller's endpoints, which all must be found)."""
    cmake = (package / "CMakeLists.txt").read_text(encoding="utf-8")
    listed = re.search(r"set\(THIS_PACKAGE_DEPENDS\n(.*?)\)", cmake, re.DOTALL)
    assert listed, "no THIS_PACKAGE_DEPENDS"
    names = listed.group(1).split()
    assert "std_srvs" in names and "pi3hat_moteus_int_msgs" in names, names
    return names[:names.index("rclcpp")]


def served() -> set[str]:
    """The ROS packages the PyPI prefix holds (the lock's ros-jazzy-* wheels) and the messages
    package the test builds."""
    prefix = f"ros-{ros2env.ROS_DISTRO}-"
    names = {pin.split("==")[0] for pin in ros2env.LOCK}
    return {n.removeprefix(prefix).replace("-", "_") for n in names if n.startswith(prefix)} | {
        "pi3hat_moteus_int_msgs"}


@pytest.mark.parametrize("robot", ROBOTS)
def test_controller_configures_up_to_rclcpp(robot: str, ros2_venv: Path, tmp_path: Path,
                                            msg_prefix: Callable[[Path], Path]) -> None:
    prefix = msg_prefix(GENERATED / "pi3hat_moteus_int_msgs")
    env = prefix_env(prefix, venv=ros2_venv)
    source = GENERATED / robot / f"{robot}_controller"
    step = run_step("configure", ["cmake", "-S", str(source), "-B", str(tmp_path / "build"),
                                  *ros2env.cmake_args(ros2_venv),
                                  f"-DCMAKE_PREFIX_PATH={prefix};{ros2env.ament_prefix(ros2_venv)}"],
                    env, timeout=300)
    out = step.output
    assert not step.ok, "rclcpp was found: this environment can build more than expected"
    found = set(re.findall(r"Found (\w+): ", out))
    layer = [*interface_packages(source), "rclcpp"]
    stop = next(n for n in layer if n not in served())
    # std_msgs is found first as a dependency of the messages package: CMake reports it there
    # without a "Found std_msgs:" line.
    assert {"ament_cmake", *layer[:layer.index(stop)]} - {"std_msgs"} <= found, out
    missing = sorted(set(re.findall(r"provided by \"(\w+)\"", out)))
    assert missing == [stop], out
    print(f"{robot}_controller: found {sorted(found)}; stops at {stop} (not on PyPI)")
