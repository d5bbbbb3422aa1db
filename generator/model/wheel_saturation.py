"""Wheel saturation: what the controller does when a wheel rate exceeds its velocity limit.

After the IK (fixed J or J(q)), when some |w_i| exceeds its limit w_max,i, `scale_twist` (the
default) scales the whole twist, so every wheel, by s = min_i w_max,i / |w_i|: the direction
of motion and the curvature are kept, the robot only goes slower. `clamp_wheels` clamps each
wheel alone (what a drive does by itself), which bends the path. The direct wheel mode does
the same with the commanded wheel vector. The limit of a wheel is the smaller of its motor
table's `limits.max_velocity` and the URDF joint velocity limit, reduced by the margin
(w_max,i = (1 - margin) limit_i); a wheel with neither is not limited.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

MODES = ("scale_twist", "clamp_wheels")  # wheels.saturation, the first is the default
MAX_MARGIN = 0.5  # the largest share of the limit kept in reserve


@dataclass(frozen=True)
class WheelSaturation:
    mode: str = MODES[0]
    margin: float = 0.0  # [1], share of each wheel's limit kept in reserve

    @property
    def scales(self) -> bool:
        return self.mode == "scale_twist"


def wheel_saturation(wheels: Mapping[str, Any]) -> WheelSaturation:
    """The saturation of schema-valid `wheels`."""
    return WheelSaturation(str(wheels.get("saturation", MODES[0])),
                           float(wheels.get("saturation_margin", 0.0)))


def wheel_limit(urdf_velocity: float | None, motor_max_velocity: float | None) -> float | None:
    """A wheel's velocity limit [rad/s] before the margin: the smaller of the positive ones
    (the URDF's, the motor table's); None when neither limits it."""
    given = [v for v in (urdf_velocity, motor_max_velocity) if v is not None and v > 0.0]
    return min(given) if given else None
