"""The tolerance model: how far each URDF wheel is from the layout the closed-form IK assumes,
and how much the comparison of the IK with the URDF physics may therefore differ.

The IK assumes one radius, spin axes along +-y of base_link, contact points on a rectangle
(+-lx, +-ly) (mecanum) or on the lines y = +-track/2 (differential), and one roller angle.
CAD exports and hand-written URDFs round (5-digit rpy, `rpy="-1.57 0 0"` for -pi/2), so each
wheel's measured value is compared with the IK's value:

* a difference up to the tolerance — `wheels.geometry_tolerance` for lengths,
  `wheels.angle_tolerance` for angles — is a warning that names it and its effect on the IK;
* beyond it the same message is an error;
* below a thousandth of the tolerance (tessellation, float noise) it is not reported.

The closed form is then compared with the URDF physics within the first-order effect of a
geometry that differs from the IK's by the tolerances: for each Jacobian entry
1.5 * sum_k |d J / d g_k| tol_k over the wheel's contact x, y, radius (geometry_tolerance)
and its rolling and roller directions (angle_tolerance); the factor 1.5 covers higher-order
terms.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from generator.kinematics.wheel_geometry import Vec3, WheelGeometry
from generator.kinematics.wheel_physics import row_sensitivities
from generator.model import drives
from generator.model.robot import Robot, Wheel
from generator.source.urdf import UrdfFacts

NOISE_LENGTH = 1e-9  # [m]
NOISE_ANGLE = 1e-7  # [deg]
QUIET = 1e-3  # of the tolerance: deviations below are not reported
SAFETY = 1.5  # covers the higher-order terms of deviations within the tolerances
STANDARD_ROLLER_ANGLES = (45.0, 135.0)  # [deg] the IK snaps a measured angle this close


@dataclass(frozen=True)
class Deviation:
    """One wheel's measured value against the value the IK uses."""

    quantity: str  # radius | contact_x | contact_y | contact_line | axis_tilt | roller_angle
    wheel: Wheel
    measured: float
    ideal: float
    tolerance: float
    effect: str  # on the IK, e.g. "0.02 % in the yaw column"
    cause: str = ""  # e.g. "rpy -1.57 of wheel_left_joint"

    @property
    def delta(self) -> float:
        return abs(self.measured - self.ideal)

    @property
    def beyond(self) -> bool:
        return self.delta > self.tolerance


@dataclass(frozen=True)
class IkLayout:
    """The values the closed form uses, and where each comes from (URDF | description)."""

    drive: str
    radius: float
    lx: float | None
    ly: float | None
    angle: float | None  # mecanum_angle [deg]
    track: float | None
    sources: dict[str, str]

    @property
    def kappa(self) -> float:
        assert self.angle is not None
        return -1.0 / math.tan(math.radians(self.angle))


def length(x: float) -> str:
    """A length for a message: micrometres below 1 mm, else millimetres."""
    x = abs(x)
    if x < 1e-6:
        return f"{x * 1e6:.2g} \u00b5m"
    return f"{x * 1e6:.0f} \u00b5m" if x < 1e-3 else f"{x * 1000:.1f} mm"


def angle(x: float) -> str:
    return f"{abs(x):.2g}\u00b0" if abs(x) < 1.0 else f"{abs(x):.1f}\u00b0"


def percent(x: float) -> str:
    """A relative effect: 2 significant digits when small, no absurd numbers when huge."""
    x = abs(x)
    if not x < 10.0:
        return "more than 1000 %"
    return f"{x * 100:.2g} %" if x < 0.095 else f"{x * 100:.0f} %"


def snapped_angle(measured: float, tolerance: float) -> float:
    """The standard roller angle (45 or 135 deg) the IK uses for a measured one within
    `tolerance`, else the measured angle itself."""
    near = min(STANDARD_ROLLER_ANGLES, key=lambda a: abs(a - measured))
    return near if abs(near - measured) <= tolerance else measured


def roller_angle(g: WheelGeometry, rho: int) -> float | None:
    """mecanum_angle implied by the modelled contact roller of `g` (None without rollers or
    for a roller parallel to the wheel axis)."""
    if g.rollers is None or abs(g.rollers.contact_axis[0]) < 1e-9:
        return None
    cx, cy = g.rollers.contact_axis[0], g.rollers.contact_axis[1]
    return math.degrees(math.atan2(1.0, rho * cy / cx))


def axis_tilt(axis: Vec3) -> float:
    """Angle [deg] between a spin axis and the base's +-y axis."""
    return math.degrees(math.acos(min(1.0, abs(axis[1]))))


def rounded_rpy(facts: UrdfFacts, base_link: str, joint: str, tolerance_deg: float) -> str:
    """The rpy values between base_link and `joint` that look like a multiple of pi/2 rounded
    (e.g. -1.57; within 5 deg or the tolerance), named for a message ("rpy -1.57 of
    wheel_left_joint"), or ""."""
    by_child = {j.child: j for j in facts.joints.values()}
    found = []
    link = facts.joints[joint].child
    while link in by_child and link != base_link:
        j = by_child[link]
        for value in j.rpy:
            k = round(value / (math.pi / 2))
            off = abs(value - k * math.pi / 2)
            if k != 0 and math.radians(NOISE_ANGLE) < off <= math.radians(max(5.0, tolerance_deg)):
                found.append(f"rpy {value:g} of {j.name}")
        link = j.parent
    return ", ".join(found)


# --------------------------------------------------------------------------- measuring


def deviations(robot: Robot, geometry: Sequence[WheelGeometry], rhos: Sequence[int],
               ik: IkLayout, ends: Sequence[int] | None = None) -> list[Deviation]:
    """Every wheel's deviation from the IK layout that is larger than float noise (`ends`:
    each row's sx, 0 for a middle wheel; all corners when not given)."""
    w = robot.wheels
    out: list[Deviation] = []
    kind = drives.DRIVES[ik.drive]
    if kind.own_radii:  # each wheel its own radius: only a declared radius can differ
        out += _scaled_radii(geometry, ik, w.geometry_tolerance)
    if kind.named:  # the IK is each wheel's own URDF geometry
        return [d for d in out if reported(d)]
    for g, rho, sx in zip(geometry, rhos, ends or [1] * len(geometry), strict=True):
        if not kind.own_radii:
            out += _radius(g, ik, w.geometry_tolerance)
        if drives.DRIVES[ik.drive].rollers:  # corners of a rectangle (or its middle), rollers
            out += _rectangle(g, ik, w.geometry_tolerance) if sx else \
                _middle(g, ik, w.geometry_tolerance)
            out += _roller(g, rho, ik, w.angle_tolerance)
        else:
            out += _line(robot, g, ik, w.geometry_tolerance, w.angle_tolerance)
        tilt = axis_tilt(g.axis)
        if tilt > NOISE_ANGLE:
            cause = rounded_rpy(robot.facts, robot.urdf.base_link, g.wheel.joint,
                                w.angle_tolerance)
            out.append(Deviation("axis_tilt", g.wheel, tilt, 0.0, w.angle_tolerance,
                                 _tilt_effect(g, ik.radius), cause))
    return [d for d in out if reported(d)]


def reported(d: Deviation) -> bool:
    """Deviations below a thousandth of their tolerance (and float noise) are not named."""
    noise = NOISE_ANGLE if d.quantity in ANGLES else NOISE_LENGTH
    return d.delta > max(noise, d.tolerance * QUIET)


ANGLES = ("axis_tilt", "roller_angle")


def _radius(g: WheelGeometry, ik: IkLayout, tol: float) -> list[Deviation]:
    if g.radius is None:
        return []
    return [Deviation("radius", g.wheel, g.radius, ik.radius, tol,
                      f"{percent(g.radius / ik.radius - 1)} in every column of its row")]


def _scaled_radii(geometry: Sequence[WheelGeometry], ik: IkLayout, tol: float) \
        -> list[Deviation]:
    """Wheels of their own radii (omni, differential): each is the IK radius times its ratio
    to the URDF's mean, so they deviate only by a declared radius that is not that mean."""
    radii = [g.radius for g in geometry if g.radius is not None]
    if len(radii) != len(geometry):
        return []
    mean = sum(radii) / len(radii)
    return [Deviation("radius", g.wheel, g.radius, ik.radius * g.radius / mean, tol,
                      f"{percent(mean / ik.radius - 1)} in every column of its row")
            for g in geometry if g.radius is not None]


def _rectangle(g: WheelGeometry, ik: IkLayout, tol: float) -> list[Deviation]:
    assert ik.lx is not None and ik.ly is not None
    arm = ik.ly + ik.kappa * ik.lx
    x, y = abs(g.contact[0]), abs(g.contact[1])
    return [Deviation("contact_x", g.wheel, x, ik.lx, tol,
                      f"{percent(arm / (ik.ly + ik.kappa * x) - 1)} in the yaw column"),
            Deviation("contact_y", g.wheel, y, ik.ly, tol,
                      f"{percent(arm / (y + ik.kappa * ik.lx) - 1)} in the yaw column")]


def _middle(g: WheelGeometry, ik: IkLayout, tol: float) -> list[Deviation]:
    """A middle wheel (LM, RM): on the y axis of the base, at the rectangle's side."""
    assert ik.lx is not None and ik.ly is not None
    x, y = g.contact[0], abs(g.contact[1])
    return [Deviation("contact_x_middle", g.wheel, abs(x), 0.0, tol,
                      f"{percent(ik.ly / (ik.ly + ik.kappa * abs(x)) - 1)} in the yaw column"),
            Deviation("contact_y", g.wheel, y, ik.ly, tol,
                      f"{percent(ik.ly / y - 1)} in the yaw column")]


def _roller(g: WheelGeometry, rho: int, ik: IkLayout, tol: float) -> list[Deviation]:
    measured = roller_angle(g, rho)
    if measured is None:
        return []
    k = -1.0 / math.tan(math.radians(measured))
    return [Deviation("roller_angle", g.wheel, measured, ik.angle or 0.0, tol,
                      f"{percent(ik.kappa / k - 1)} in the vy column")]


def _line(robot: Robot, g: WheelGeometry, ik: IkLayout, tol: float, tol_deg: float) \
        -> list[Deviation]:
    assert ik.track is not None
    half = ik.track / 2
    side = 1.0 if g.wheel.left else -1.0
    cause = rounded_rpy(robot.facts, robot.urdf.base_link, g.wheel.joint, tol_deg)
    return [Deviation("contact_line", g.wheel, g.contact[1], side * half, tol,
                      f"{percent(half / abs(g.contact[1]) - 1)} in the yaw column",
                      f"axis tilted {angle(axis_tilt(g.axis))} by {cause}" if cause else "")]


def _tilt_effect(g: WheelGeometry, radius: float) -> str:
    r = g.radius if g.radius is not None else radius
    shift = r * math.hypot(g.up[0], g.up[1])
    heading = math.degrees(math.atan2(abs(g.rolling[1]), abs(g.rolling[0])))
    text = f"the contact moves {length(shift)} sideways"
    if heading > NOISE_ANGLE:
        leak = percent(math.tan(math.radians(heading)))
        text += f", the rolling direction turns {angle(heading)} ({leak} of vx leaks into vy)"
    return text


# --------------------------------------------------------------------------- reporting

_FIX = {
    "radius": "the IK assumes one radius: fix the URDF, declare wheels.radius, or use drive: "
              "rollers, whose rows keep each wheel's radius",
    "contact_x": "the four contacts must form a rectangle centred on base_link: check the "
                 "URDF or wheels.nominal_posture",
    "contact_y": "the four contacts must form a rectangle centred on base_link: check the "
                 "URDF or wheels.nominal_posture",
    "contact_x_middle": "a middle pair (LM, RM) must touch the ground at x = 0 of base_link, "
                        "between the corners: check the URDF or wheels.nominal_posture",
    "contact_line": "the wheels of a side must touch the ground on one line, the two lines "
                    "symmetric about the base's x axis: fix the URDF",
    "axis_tilt": "the IK assumes spin axes along +-y of base_link: fix the joint rpy in the URDF",
    "roller_angle": "the IK assumes one roller angle: fix the URDF's roller joints",
}
_MIRRORED = ("one wheel is mounted mirrored (X pattern: LF and RH rollers parallel, LH and RF "
             "parallel; a middle pair LM like LF, RM like RF): fix the URDF")
_DECLARED_FIX = "remove the key to use the URDF value, or fix the URDF"
# quantity -> (the IK parameter it is compared with, how the URDF value is named)
PARAMETER = {"radius": ("radius", "wheel radius"),
             "contact_x": ("driveshaft_x", "contact point x"),
             "contact_y": ("driveshaft_y", "contact point y"),
             "contact_line": ("track_width", "track width (left to right contact lines)"),
             "roller_angle": ("mecanum_angle", "roller angle (modelled rollers)")}


@dataclass(frozen=True)
class Finding:
    """One diagnostic: the worst deviation of a quantity, described for all wheels."""

    quantity: str
    worst: Deviation
    message: str
    declared: bool  # the IK value is declared in the description (report at its key)

    @property
    def error(self) -> bool:
        return self.worst.beyond


@dataclass(frozen=True)
class _Context:
    ik: IkLayout
    robot: Robot
    geometry: Sequence[WheelGeometry]
    urdf: Mapping[str, float]  # the URDF's value of each IK parameter (means, median angle)


def findings(items: Sequence[Deviation], ik: IkLayout, robot: Robot,
             geometry: Sequence[WheelGeometry], urdf: Mapping[str, float]) -> list[Finding]:
    """One finding per quantity, naming its worst wheel (the first in description order
    among equals), in a fixed order."""
    ctx = _Context(ik, robot, geometry, urdf)
    order = {w.joint: i for i, w in enumerate(robot.wheels.wheels)}
    out = []
    for quantity, describe in _DESCRIBE.items():
        group = [d for d in items if d.quantity == quantity]
        if not group:
            continue
        worst = max(group, key=lambda d: (float(f"{d.delta / d.tolerance:.9g}"),
                                          -order[d.wheel.joint]))
        key = PARAMETER.get(quantity, ("", ""))[0]
        declared = ik.sources.get(key) == "description" and key in urdf
        message = _declared_text(group, worst, ctx) if declared else \
            describe(group, worst, ctx)
        out.append(Finding(quantity, worst, message, declared))
    return out


def _verdict(d: Deviation, declared: bool = False) -> str:
    key, unit = ("angle_tolerance", angle) if d.quantity in ANGLES else \
        ("geometry_tolerance", length)
    if not d.beyond:
        return f"within wheels.{key} ({unit(d.tolerance)})"
    fix = _DECLARED_FIX if declared else \
        _MIRRORED if d.quantity == "roller_angle" and d.delta > 45.0 else _FIX[d.quantity]
    return f"beyond wheels.{key} ({unit(d.tolerance)}): {fix}"


def _span(group: Sequence[Deviation], fmt: str) -> str:
    lo, hi = min(d.measured for d in group), max(d.measured for d in group)
    return format(lo, fmt) if format(lo, fmt) == format(hi, fmt) else \
        f"{format(lo, fmt)}..{format(hi, fmt)}"


def _ik_effect(quantity: str, ik: IkLayout, urdf: Mapping[str, float]) -> str:
    """How far off the IK is with the declared value instead of the URDF's."""
    if quantity == "radius":
        return f"every wheel rate is {percent(urdf['radius'] / ik.radius - 1)} off"
    if quantity == "roller_angle":
        k_urdf = -1.0 / math.tan(math.radians(urdf["mecanum_angle"]))
        return f"the vy column of the IK is {percent(ik.kappa / k_urdf - 1)} off"
    if quantity == "contact_line":
        assert ik.track is not None
        return f"the yaw column of the IK is {percent(ik.track / urdf['track_width'] - 1)} off"
    assert ik.lx is not None and ik.ly is not None
    lx, ly = urdf.get("driveshaft_x", ik.lx), urdf.get("driveshaft_y", ik.ly)
    arm = ly + ik.kappa * lx
    mine = ly + ik.kappa * ik.lx if quantity == "contact_x" else ik.ly + ik.kappa * lx
    return f"the yaw column of the IK is {percent(mine / arm - 1)} off"


def _declared_text(group: Sequence[Deviation], d: Deviation, ctx: _Context) -> str:
    """A declared value against the URDF: value, URDF value, difference, effect, fix."""
    key, what = PARAMETER[d.quantity]
    value = {"radius": ctx.ik.radius, "driveshaft_x": ctx.ik.lx, "driveshaft_y": ctx.ik.ly,
             "mecanum_angle": ctx.ik.angle, "track_width": ctx.ik.track}[key]
    assert value is not None
    urdf = ctx.urdf[key]
    unit = angle if d.quantity in ANGLES else length
    # one wheel's contact line is half a track width
    wheel_delta = 2 * d.delta if d.quantity == "contact_line" else d.delta
    worst = "" if abs(wheel_delta - abs(value - urdf)) <= d.tolerance * QUIET else \
        f" ({d.wheel.joint}: {unit(d.delta)})"
    return (f"{value:g} differs from the URDF {what} = {urdf:.6g} by {unit(value - urdf)}"
            f"{worst}; {_ik_effect(d.quantity, ctx.ik, ctx.urdf)}; {_verdict(d, True)}")


Describe = Callable[[Sequence[Deviation], Deviation, _Context], str]


def _radius_text(group: Sequence[Deviation], d: Deviation, ctx: _Context) -> str:
    return (f"wheel radius {_span(group, '.6g')} m in the URDF; the IK uses "
            f"{ctx.ik.radius:.6g} m: {d.wheel.joint} is {length(d.delta)} off, {d.effect}; "
            f"{_verdict(d)}")


def _contact_text(axis: str) -> Describe:
    def text(group: Sequence[Deviation], d: Deviation, ctx: _Context) -> str:
        return (f"contact points at |{axis}| = {_span(group, '.6g')} m; the IK uses l{axis} = "
                f"{d.ideal:.6g} m: {d.wheel.joint} is {length(d.delta)} off, {d.effect}; "
                f"{_verdict(d)}")
    return text


def _middle_text(group: Sequence[Deviation], d: Deviation, ctx: _Context) -> str:
    return (f"middle wheels touch the ground at |x| = {_span(group, '.6g')} m; the IK puts "
            f"them at x = 0: {d.wheel.joint} is {length(d.delta)} off, {d.effect}; "
            f"{_verdict(d)}")


def _line_text(group: Sequence[Deviation], d: Deviation, ctx: _Context) -> str:
    shifts = [g.measured - g.ideal for g in group]
    sides = {g.wheel.left for g in group}
    if len(sides) == 2 and (all(s > 0 for s in shifts) or all(s < 0 for s in shifts)):
        head = f"contact lines {length(min(abs(s) for s in shifts))} off centre"
    else:
        head = f"the contact of {d.wheel.joint} is {length(d.delta)} off its line"
    cause = f" ({d.cause})" if d.cause else ""
    assert ctx.ik.track is not None
    return (f"{head}{cause}; the IK uses y = +-{ctx.ik.track / 2:.6g} m: {d.wheel.joint} at "
            f"y = {d.measured:+.6f}, {d.effect}; {_verdict(d)}")


def _roller_text(group: Sequence[Deviation], d: Deviation, ctx: _Context) -> str:
    joints = sum(g.rollers.count for g in ctx.geometry if g.rollers)
    return (f"rollers at {_span(group, '.3f')}\u00b0 (modelled, {joints} joints); the IK uses "
            f"{ctx.ik.angle:g}\u00b0: {d.wheel.joint} is {angle(d.delta)} off, {d.effect}; "
            f"{_verdict(d)}")


def _tilt_text(group: Sequence[Deviation], d: Deviation, ctx: _Context) -> str:
    cause = f" by {d.cause}" if d.cause else ""
    tilted = f" ({len(group)} wheels tilted)" if len(group) > 1 else ""
    return (f"spin axis of {d.wheel.joint} tilted {angle(d.delta)} from +-y{cause}{tilted}: "
            f"{d.effect}; {_verdict(d)}")


_DESCRIBE: dict[str, Describe] = {
    "radius": _radius_text,
    "contact_x": _contact_text("x"),
    "contact_y": _contact_text("y"),
    "contact_x_middle": _middle_text,
    "contact_line": _line_text,
    "roller_angle": _roller_text,
    "axis_tilt": _tilt_text,
}


# --------------------------------------------------------------------------- check bounds


def jacobian_tolerance(robot: Robot, geometry: Sequence[WheelGeometry],
                       directions: Sequence[Vec3], radius: float) -> np.ndarray:
    """n x 3: how far each closed-form Jacobian entry may be from the URDF physics."""
    w = robot.wheels
    kind = w.type
    assert kind is not None
    tol = np.array([w.geometry_tolerance] * 3 + [math.radians(w.angle_tolerance)] * 2)
    assert len(directions) == len(geometry)
    sensitivities = row_sensitivities(
        [g.contact[0] for g in geometry], [g.contact[1] for g in geometry],
        [g.radius if g.radius is not None else radius for g in geometry],
        [g.rolling[:2] for g in geometry], [c[:2] for c in directions] if kind.rollers else None)
    return np.array([SAFETY * (sens @ tol) for sens in sensitivities])
