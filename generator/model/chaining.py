"""The reference interfaces a chainable controller exports (command.chainable), one row each.

ros2_control's ChainableControllerInterface exports command interfaces named
`<controller>/<interface>` that a preceding controller claims and writes; the generated
controller reads them in its update() instead of its topics while it is in chained mode. The
names follow ros2_controllers' mecanum_drive_controller (`linear/x/velocity`,
`linear/y/velocity`, `angular/z/velocity`) and, for joints, ros2_control's
`<joint>/position`. A drive without a lateral axis (differential, skid) exports no
`linear/y/velocity`, as diff_drive_controller exports none. Their order here is their index
in `reference_interfaces_` and in core/chaining.hpp.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from generator.model.features import Features

Target = Literal["vx", "vy", "wz", "joint"]


@dataclass(frozen=True)
class ReferenceInterface:
    name: str  # the interface name below the controller's name
    target: Target  # the twist axis it sets, or a joint's position reference
    joint: int = -1  # the joint's index among the joints (target "joint")
    joint_name: str = ""

    @property
    def meaning(self) -> str:
        """The core input it sets, for people (the README)."""
        if self.target == "joint":
            return f"the position reference of {self.joint_name}"
        return {"vx": "the twist's vx [m/s]", "vy": "the twist's vy [m/s]",
                "wz": "the twist's wz [rad/s]"}[self.target]


TWIST_REFERENCES: tuple[tuple[str, Target, bool], ...] = (
    # (name, twist axis, only for drives with a lateral axis)
    ("linear/x/velocity", "vx", False),
    ("linear/y/velocity", "vy", True),
    ("angular/z/velocity", "wz", False),
)


def reference_interfaces(features: Features,
                         joints: tuple[str, ...]) -> tuple[ReferenceInterface, ...]:
    """The exported reference interfaces, in export order (none unless chainable)."""
    if not features.chainable:
        return ()
    twist = tuple(ReferenceInterface(name, axis) for name, axis, lateral in TWIST_REFERENCES
                  if features.twist and (features.lateral or not lateral))
    legs = tuple(ReferenceInterface(f"{joint}/position", "joint", j, joint)
                 for j, joint in enumerate(joints)) if features.joints else ()
    return twist + legs
