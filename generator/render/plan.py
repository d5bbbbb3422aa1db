"""Which template produces which output path, and when.

The template tree mirrors the output tree: `__pkg__`, `__robot__`, `__controller__` and
`__msgpkg__` in a template path are replaced by the controller package, robot, controller
and message package names,
and the `.j2` suffix is dropped. Conditions decide per robot which files exist.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from generator.render.view import CORE_CONCEPTS, CORE_TESTS, MESSAGES, ControllerView, has

Condition = Callable[[ControllerView], bool]


@dataclass(frozen=True)
class Entry:
    template: str  # relative to templates/
    condition: Condition | None = None

    def output(self, names: dict[str, str]) -> str:
        path = self.template.removesuffix(".j2").split("/", 1)[1]
        for placeholder, value in names.items():
            path = path.replace(placeholder, value)
        return path


def _needs(feature: str | None) -> Condition | None:
    """The condition of a file that exists when `feature` (model/features.py) is enabled."""
    return None if feature is None else lambda v: has(v.features, feature)


CONTROLLER: tuple[Entry, ...] = (
    Entry("controller/__pkg__/package.xml.j2"),
    Entry("controller/__pkg__/CMakeLists.txt.j2"),
    Entry("controller/__pkg__/__pkg__.xml.j2"),
    Entry("controller/__pkg__/.clang-format.j2"),
    Entry("controller/__pkg__/include/__pkg__/core.hpp.j2"),
    *(Entry(f"controller/__pkg__/include/__pkg__/core/{c}.hpp.j2", _needs(need))
      for c, need in CORE_CONCEPTS),
    Entry("controller/__pkg__/include/__pkg__/ros2_compat.hpp.j2"),
    Entry("controller/__pkg__/include/__pkg__/__pkg__.hpp.j2"),
    Entry("controller/__pkg__/src/__pkg__.cpp.j2"),
    Entry("controller/__pkg__/src/__pkg___parameters.yaml.j2"),
    Entry("controller/__pkg__/config/__robot___controllers.yaml.j2"),
    Entry("controller/__pkg__/urdf/__robot__.ros2_control.xacro.j2"),
    Entry("controller/__pkg__/urdf/__robot___mock.urdf.j2"),
    Entry("controller/__pkg__/urdf/__robot___gazebo.urdf.xacro.j2",
          lambda v: v.hardware.gazebo is not None),
    Entry("controller/__pkg__/launch/__robot___control.launch.py.j2"),
    Entry("controller/__pkg__/rviz/__robot__.rviz.j2"),
    Entry("controller/__pkg__/test/core_test_support.hpp.j2"),
    *(Entry(f"controller/__pkg__/test/test_{t}.cpp.j2", _needs(need)) for t, need in CORE_TESTS),
    Entry("controller/__pkg__/test/test_load___controller__.cpp.j2"),  # ros2_controllers'
    Entry("controller/__pkg__/test/test___robot___bringup.py.j2"),  # launch_testing
    Entry("controller/__pkg__/README.md.j2"),
)

MESSAGE_PACKAGE: tuple[Entry, ...] = (
    Entry("messages/__msgpkg__/package.xml.j2"),
    Entry("messages/__msgpkg__/CMakeLists.txt.j2"),
    *(Entry(f"messages/__msgpkg__/msg/{m}.msg.j2") for m in MESSAGES),
)

LAYOUT_SVG = "docs/wheel_layout.svg"
POSTURES_SVG = "docs/wheel_postures.svg"  # wheels.kinematics: posture
SATURATION_SVG = "docs/wheel_saturation.svg"  # an IK and every wheel with a velocity limit


def controller_entries(view: ControllerView) -> list[tuple[Entry, str]]:
    """(entry, output path relative to generated/<robot>/) for one robot."""
    names = {"__pkg__": view.package, "__robot__": view.robot,
             "__controller__": view.controller_name}
    return [(e, e.output(names)) for e in CONTROLLER if e.condition is None or e.condition(view)]


def message_entries(package: str) -> list[tuple[Entry, str]]:
    """(entry, output path relative to generated/<package>/, which is the package itself)."""
    return [(e, e.output({"__msgpkg__": ""}).removeprefix("/")) for e in MESSAGE_PACKAGE]
