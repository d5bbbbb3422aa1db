"""Motion limits of the twist: per-axis acceleration, deceleration and jerk (wheels.motion_limits).

The twist a driving robot follows is clamped to `wheels.twist_limits`, then, when the
description declares motion limits, its rate and jerk are limited per axis over the measured
update period (core/motion_limits.hpp). A value of 0 (or a key left out) leaves that quantity of
that axis unlimited. The deceleration bounds a step that moves the axis towards zero (braking,
and the braking part of a reversal), the acceleration every other step; without a declared
deceleration the acceleration bounds both (control_toolbox's speed limiter's convention).

Nothing here validates: the schema bounds the numbers, validate/checks.py refuses a lateral
axis on a drive without one.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

AXES = "xyz"
QUANTITIES = ("acceleration", "deceleration", "jerk")  # the keys of one axis
UNITS = {"x": ("m/s^2", "m/s^2", "m/s^3"), "y": ("m/s^2", "m/s^2", "m/s^3"),
         "z": ("rad/s^2", "rad/s^2", "rad/s^3")}


@dataclass(frozen=True)
class AxisLimits:
    """One axis' bounds; 0 = not limited."""

    acceleration: float = 0.0  # [m/s^2 or rad/s^2]
    deceleration: float = 0.0  # [m/s^2 or rad/s^2]; 0: the acceleration bounds braking too
    jerk: float = 0.0  # [m/s^3 or rad/s^3]

    @property
    def limited(self) -> bool:
        return any(v > 0 for v in (self.acceleration, self.deceleration, self.jerk))


@dataclass(frozen=True)
class MotionLimits:
    x: AxisLimits = field(default_factory=AxisLimits)
    y: AxisLimits = field(default_factory=AxisLimits)
    z: AxisLimits = field(default_factory=AxisLimits)

    @property
    def declared(self) -> bool:
        """Some axis has a bound: the controller gets the motion limits stage."""
        return any(self.axis(a).limited for a in AXES)

    def axis(self, name: str) -> AxisLimits:
        limits: AxisLimits = getattr(self, name)
        return limits


def motion_limits(wheels: Mapping[str, Any]) -> MotionLimits:
    """The motion limits of schema-valid `wheels` (none when `motion_limits` is absent)."""
    declared = wheels.get("motion_limits") or {}
    return MotionLimits(**{a: AxisLimits(**{q: float(declared.get(a, {}).get(q, 0.0))
                                            for q in QUANTITIES})
                           for a in AXES})
