"""The kinematics of each drive type: its no-slip rows as CasADi expressions of the
controller's runtime parameters, the parameters derived from the URDF, and the fixed-geometry
IK/FK function the controller evaluates (CasADi-generated C, like the posture kinematics).

One class per drive of generator/model/drives.py's registry (`KINEMATICS`, same keys):
* `runtime`: the core::Params members the function reads (the ROS parameters of the same
  names), in the order of its input vector; `guards`: what the controller refuses first.
* `rate(row, g, twist)`: the wheel rate of one IK row in the drive's geometry symbols g
  (radius r, and lx, ly, k or the track t), `symbols(p)`: those from the runtime parameters.
  Omni and rollers (named wheels anywhere) share RollerWheelKinematics: each row is the
  wheel's own URDF geometry, its contact roller from `roller_axes` (modelled or declared).
* `parameters(...)`: the geometry the IK uses, declared or measured in the URDF.

The fixed function (`fixed_function`) stacks the rows of any number of wheels into J
(n x 3) and inverts it on the drive's observable columns by least squares,
(J^T J)^-1 J^T with the normal matrix inverted in closed form; the other rows of the FK are 0.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from typing import Any, ClassVar

import casadi as ca
import numpy as np

from generator.base.recent import Recent
from generator.kinematics.tolerances import roller_angle, snapped_angle
from generator.kinematics.wheel_geometry import Vec3, WheelGeometry
from generator.model import drives
from generator.model.drives import DifferentialGeometry, MecanumGeometry, RollerGeometry
from generator.model.robot import Robot, Wheel
from generator.source.load import PathKey

Report = Callable[[PathKey, str], None]  # an error at a description key
Symbols = Mapping[str, Any]  # name -> SX (or a number)


@dataclass(frozen=True)
class WheelRow:
    """The structure of one IK row, fixed at generation time."""

    position: str
    joint: str
    sign: int  # s: +1 when a positive joint rate drives forward
    sx: int  # +1 front, -1 hind (mecanum)
    sy: int  # +1 left, -1 right
    rho: int  # sx * sy: the roller diagonal of the X pattern (mecanum), else 0
    # Drives whose wheels are named freely (omni): the wheel's own URDF geometry, rounded
    contact: tuple[float, float] = (0.0, 0.0)  # (x, y) in base_link [m]
    rolling: tuple[float, float] = (0.0, 0.0)  # unit, for a positive joint rate
    scale: float = 1.0  # its radius / the URDF's mean (drives with own radii), else 1
    # Roller wheels (rollers): the ground-plane axis of the contact roller, unit; None where
    # the rolling direction is the only constraint (omni) or the drive has a closed form
    roller: tuple[Any, Any] | None = None


@dataclass(frozen=True)
class Parameters:
    radius: float
    driveshaft_x: float | None
    driveshaft_y: float | None
    mecanum_angle: float | None
    track_width: float | None
    sources: dict[str, str] = field(default_factory=dict)  # URDF | description | default
    measured: dict[str, float] = field(default_factory=dict)  # the URDF's value of each key

    @property
    def kappa(self) -> float:
        """Roller factor k = -cot(mecanum_angle); 1 for the standard 135 deg X pattern."""
        assert self.mecanum_angle is not None
        return -1.0 / math.tan(math.radians(self.mecanum_angle))

    @property
    def yaw_arm(self) -> float:
        """The yaw coefficient of the mecanum IK: ly + k lx (= lx + ly at 135 deg)."""
        assert self.driveshaft_x is not None and self.driveshaft_y is not None
        return self.driveshaft_y + self.kappa * self.driveshaft_x


@dataclass(frozen=True)
class Runtime:
    """One runtime parameter of the fixed function: core::Params member and Parameters field."""

    member: str
    field: str
    comment: str = ""  # after the member in core::Params


@dataclass(frozen=True)
class Sample:
    """A value of a core::Params member for the drive's GoogleTest of make_config."""

    member: str
    value: str  # C++ literal
    why: str


@dataclass(frozen=True)
class Guard:
    """A parameter check of make_kinematics: C++ condition on `p` (core::Params) and the
    static message when it does not hold (kPi is in scope)."""

    condition: str
    message: str


RADIUS = Runtime("wheel_rad", "radius")


# --------------------------------------------------------------------------- shared helpers


def exact(x: float) -> float:
    """Round to 1e-12 (a picometre, or 1e-12 rad): far below any tolerance, far above the
    last-bit differences of different floating-point summation orders."""
    return round(x, 12) + 0.0


def mean(values: Sequence[float]) -> float:
    """Left-to-right mean, rounded: generated files must not depend on the CPU's SIMD path
    (numpy dispatches its reductions at run time), so derived values drop float noise."""
    return exact(sum(values) / len(values))


def mean_abs(values: Sequence[float]) -> float:
    return mean([abs(v) for v in values])


def choose(declared: float | None, urdf: float | None, key: str,
           measured: dict[str, float]) -> tuple[float | None, str]:
    """The declared value, else the URDF's; the URDF's is kept in `measured` (each wheel is
    compared with the IK's value by the tolerance model)."""
    if urdf is not None:
        measured[key] = urdf
    return (urdf, "URDF") if declared is None else (declared, "description")


def wheel_path(wheel: Wheel, robot: Robot) -> PathKey:
    names = robot.doc.get(("wheels", "joints", wheel.position))
    if isinstance(names, list):
        return ("wheels", "joints", wheel.position, names.index(wheel.joint))
    return ("wheels", "joints", wheel.position)


@cache
def twist_symbols() -> tuple[ca.SX, ca.SX, ca.SX]:
    return ca.SX.sym("vx"), ca.SX.sym("vy"), ca.SX.sym("wz")


# --------------------------------------------------------------------------- the drives


class FixedDrive:
    """The kinematics of one drive type. Subclasses set the class attributes."""

    model: ClassVar[drives.Drive]
    runtime: ClassVar[tuple[Runtime, ...]]  # wheel_rad first
    guards: ClassVar[tuple[Guard, ...]]
    # make_config's GoogleTest: values refused (one at a time), then accepted; the values
    # the posture kinematics ignore; the test's name
    refused: ClassVar[tuple[Sample, ...]] = ()
    accepted: ClassVar[tuple[Sample, ...]] = ()
    unused_in_posture: ClassVar[tuple[Sample, ...]] = ()
    refusal_test: ClassVar[str] = ""

    def rho(self, sx: int, sy: int) -> int:
        """The roller diagonal of a wheel at (sx, sy): 0 without rollers."""
        return 0

    def row(self, g: WheelGeometry, radius: float, roller: Vec3 | None = None) -> WheelRow:
        """The IK row of the wheel `g` (`radius`: the URDF's mean wheel radius, each wheel's
        ratio to it kept where the drive has per-wheel radii; `roller`: its contact roller's
        axis where the drive reads one per wheel, `roller_axes`)."""
        w = g.wheel
        sy = 1 if w.left else -1
        sx = self.model.positions[w.position][0]
        return WheelRow(w.position, w.joint, g.sign, sx, sy, self.rho(sx, sy))

    def ideal_row(self, position: str, sign: int, sx: int, sy: int, g: Symbols) -> WheelRow:
        """A row at the corner (sx, sy) of the ideal layout (the symbolic identity)."""
        return WheelRow(position, position, sign, sx, sy, self.rho(sx, sy))

    def roller_axes(self, robot: Robot, geometry: Sequence[WheelGeometry],
                    report: Report) -> list[Vec3 | None]:
        """Per wheel, the contact roller's axis the row uses (None: the drive needs none)."""
        return [None] * len(geometry)

    def symbols(self, p: Symbols) -> dict[str, Any]:
        """The geometry symbols of `rate` from the runtime parameters `p` (by member)."""
        raise NotImplementedError

    def rate(self, row: WheelRow, g: Symbols, twist: Sequence[Any]) -> Any:
        raise NotImplementedError

    def ideal(self, row: WheelRow, g: Symbols) -> tuple[Any, Any, tuple[Any, Any] | None]:
        """(contact x, y, unnormalised roller axis or None) of `row` in the ideal layout."""
        raise NotImplementedError

    def directions(self, rows: Sequence[WheelRow], geometry: Sequence[WheelGeometry],
                   params: Parameters) -> list[Vec3]:
        """Per wheel, the ground-plane direction that must not slip."""
        return [g.rolling for g in geometry]

    def parameters(self, robot: Robot, geometry: Sequence[WheelGeometry],
                   rows: Sequence[WheelRow], report: Report, radius: float,
                   sources: dict[str, str], measured: dict[str, float]) -> Parameters | None:
        raise NotImplementedError


def roller_direction(row: WheelRow, angle: float) -> Vec3:
    """Ground-projected axis of the contact roller implied by mecanum_angle (X pattern)."""
    c = np.array([1.0, row.rho / math.tan(math.radians(angle)), 0.0])
    c = c / np.linalg.norm(c)
    return (float(c[0]), float(c[1]), 0.0)


class MecanumKinematics(FixedDrive):
    """rate_i = s_i / r (vx - rho_i k vy - sy_i (ly + k lx) wz), k = -cot(mecanum_angle), at
    the corners; a middle wheel (px = 0): s_i / r (vx - rho_i k vy - sy_i ly wz)."""

    model = drives.DRIVES["mecanum"]
    runtime = (RADIUS, Runtime("driveshaft_x", "driveshaft_x"),
               Runtime("driveshaft_y", "driveshaft_y"),
               Runtime("mecanum_angle", "mecanum_angle", "degrees"))
    # each parameter's own rules (finite, > 0, the roller angle) are check_params' (the
    # parameter rows); what is left relates several of them
    guards = (
        Guard("std::abs(p.driveshaft_y - std::cos(p.mecanum_angle * kPi / 180.0) / "
              "std::sin(p.mecanum_angle * kPi / 180.0) * p.driveshaft_x) >= 1e-9",
              "driveshaft_y + (-cot(mecanum_angle)) * driveshaft_x is 0: no yaw authority"),
    )

    refused = (Sample("mecanum_angle", "90.0", "rollers along the rolling direction: vy is "
                      "unobservable"),
               Sample("mecanum_angle", "179.9", "rollers along the wheel axis: no traction"))
    accepted = (Sample("mecanum_angle", "45.0", ""),)
    unused_in_posture = (Sample("mecanum_angle", "90.0", "not used: J(q) comes from the URDF "
                                "chains"), Sample("driveshaft_x", "-1.0", ""))
    refusal_test = "RejectsRollerAnglesThatLoseTheLateralAxis"

    def rho(self, sx: int, sy: int) -> int:
        return drives.Mecanum.diagonal(sx, sy)

    def symbols(self, p: Symbols) -> dict[str, Any]:
        angle = p["mecanum_angle"] * (math.pi / 180.0)
        return {"r": p["wheel_rad"], "lx": p["driveshaft_x"], "ly": p["driveshaft_y"],
                "k": -ca.cos(angle) / ca.sin(angle)}

    def rate(self, row: WheelRow, g: Symbols, twist: Sequence[Any]) -> Any:
        vx, vy, wz = twist
        # the yaw arm py + rho k px: sy (ly + k lx) at a corner, sy ly in the middle (px = 0)
        arm = row.sy * (g["ly"] + g["k"] * g["lx"]) if row.sx else row.sy * g["ly"]
        return row.sign * (vx - row.rho * g["k"] * vy - arm * wz) / g["r"]

    def ideal(self, row: WheelRow, g: Symbols) -> tuple[Any, Any, tuple[Any, Any] | None]:
        return row.sx * g["lx"], row.sy * g["ly"], (1, -row.rho * g["k"])

    def directions(self, rows: Sequence[WheelRow], geometry: Sequence[WheelGeometry],
                   params: Parameters) -> list[Vec3]:
        """The contact roller axis: modelled rollers, else mecanum_angle's X pattern."""
        assert params.mecanum_angle is not None
        return [g.rollers.contact_axis if g.rollers else
                roller_direction(row, params.mecanum_angle)
                for g, row in zip(geometry, rows, strict=True)]

    def parameters(self, robot: Robot, geometry: Sequence[WheelGeometry],
                   rows: Sequence[WheelRow], report: Report, radius: float,
                   sources: dict[str, str], measured: dict[str, float]) -> Parameters | None:
        w = robot.wheels
        assert isinstance(w.geometry, MecanumGeometry)
        lx_urdf = mean_abs([g.contact[0] for g, row in zip(geometry, rows, strict=True)
                            if row.sx])  # the corners: a middle pair sits at x = 0
        ly_urdf = mean_abs([g.contact[1] for g in geometry])
        angle_urdf = _roller_angle(robot, geometry, rows, report)
        declared_angle = robot.doc.get(("wheels", "mecanum_angle"))
        angle, a_src = choose(None if declared_angle is None else float(declared_angle),
                              angle_urdf, "mecanum_angle", measured)
        if angle is not None and declared_angle is None:
            angle = snapped_angle(angle, w.angle_tolerance)
        if angle is None:
            angle, a_src = w.geometry.mecanum_angle, "default"
        problem = drives.Mecanum.angle_problem(angle)
        if problem:
            report(("wheels", "mecanum_angle"), problem)
            return None
        kappa = -1.0 / math.tan(math.radians(angle))
        shaft = w.geometry.driveshaft
        decl_x, decl_y = shaft if shaft else (None, None)
        lx, x_src = choose(decl_x, lx_urdf, "driveshaft_x", measured)
        ly, y_src = choose(decl_y, ly_urdf, "driveshaft_y", measured)
        if abs(ly_urdf + kappa * lx_urdf) < 1e-6:
            report(("wheels", "mecanum_angle"), "with this roller angle and wheel layout the "
                   "wheels cannot produce a yaw rate (ly + k lx = 0)")
        sources.update(driveshaft_x=x_src, driveshaft_y=y_src, mecanum_angle=a_src)
        return Parameters(radius, lx, ly, angle, None, sources, measured)


def _roller_angle(robot: Robot, geometry: Sequence[WheelGeometry], rows: Sequence[WheelRow],
                  report: Report) -> float | None:
    """mecanum_angle implied by modelled rollers (None without them): the median over the
    wheels, so that one mirrored wheel stands out instead of shifting the value."""
    angles = []
    for g, row in zip(geometry, rows, strict=True):
        if g.rollers is None:
            return None
        measured = roller_angle(g, row.rho)
        if measured is None:
            report(wheel_path(g.wheel, robot), f"the contact roller of {g.wheel.joint} is "
                   "parallel to the wheel axis; it cannot drive the wheel")
            return None
        angles.append(measured)
    ordered = sorted(angles)
    middle = len(ordered) // 2
    return exact(ordered[middle] if len(ordered) % 2 else
                 (ordered[middle - 1] + ordered[middle]) / 2)


class DifferentialKinematics(FixedDrive):
    """rate_i = s_i / (r q_i) (vx - sy_i (track / 2) wz), q_i the wheel's radius over the
    mean of the URDF's (1 when all are equal)."""

    model = drives.DRIVES["differential"]
    runtime = (RADIUS, Runtime("track_width", "track_width"))
    guards = ()

    def row(self, g: WheelGeometry, radius: float, roller: Vec3 | None = None) -> WheelRow:
        own = g.radius / radius if g.radius is not None else 1.0  # its ratio to the mean
        return dataclasses.replace(super().row(g, radius), scale=exact(own))

    def symbols(self, p: Symbols) -> dict[str, Any]:
        return {"r": p["wheel_rad"], "t": p["track_width"]}

    def rate(self, row: WheelRow, g: Symbols, twist: Sequence[Any]) -> Any:
        vx, _, wz = twist
        r = g["r"] if row.scale == 1.0 else g["r"] * row.scale
        return row.sign * (vx - row.sy * (g["t"] / 2) * wz) / r

    def ideal(self, row: WheelRow, g: Symbols) -> tuple[Any, Any, tuple[Any, Any] | None]:
        return row.sx * g["lx"], row.sy * g["t"] / 2, None

    def parameters(self, robot: Robot, geometry: Sequence[WheelGeometry],
                   rows: Sequence[WheelRow], report: Report, radius: float,
                   sources: dict[str, str], measured: dict[str, float]) -> Parameters | None:
        assert isinstance(robot.wheels.geometry, DifferentialGeometry)
        lefts = [g.contact[1] for g, row in zip(geometry, rows, strict=True) if row.sy > 0]
        rights = [g.contact[1] for g, row in zip(geometry, rows, strict=True) if row.sy < 0]
        t_urdf = exact(mean(lefts) - mean(rights))
        track, sources["track_width"] = choose(robot.wheels.geometry.track_width, t_urdf,
                                               "track_width", measured)
        return Parameters(radius, None, None, None, track, sources, measured)


class RollerWheelKinematics(FixedDrive):
    """Roller wheels anywhere (omni, and mecanum without fixed positions): nothing may slip
    along the contact roller's axis c_i, so
        rate_i = (c_i . (v + wz x p_i)) / (r s_i (c_i . d_i))
    with p_i the contact point, d_i the rolling direction for a positive joint rate, s_i the
    wheel's radius over the mean of the URDF's (r = wheel_rad: the mean, or the declared
    radius), all the URDF's. An omni wheel's roller lies along d_i (c_i = d_i, c_i . d_i = 1):
    the omni row is the rollers row at that roller angle. Subclasses bind the drive."""

    runtime = (RADIUS,)
    guards = ()

    def row(self, g: WheelGeometry, radius: float, roller: Vec3 | None = None) -> WheelRow:
        r = g.radius if g.radius is not None else radius
        c = None if roller is None else (exact(roller[0]), exact(roller[1]))
        return WheelRow(g.wheel.position, g.wheel.joint, g.sign, 0, 0, 0,
                        (exact(g.contact[0]), exact(g.contact[1])),
                        (exact(g.rolling[0]), exact(g.rolling[1])), exact(r / radius), c)

    def ideal_row(self, position: str, sign: int, sx: int, sy: int, g: Symbols) -> WheelRow:
        """At the corner (sx, sy) rolling along +-x; with rollers, the X pattern's contact
        roller (1, -rho k) (k = -cot of the mecanum angle, symbolic)."""
        roller = (1, -drives.Mecanum.diagonal(sx, sy) * g["k"]) if self.model.rollers else None
        return WheelRow(position, position, sign, sx, sy, 0, (sx * g["lx"], sy * g["ly"]),
                        (sign, 0), 1.0, roller)

    def roller_axes(self, robot: Robot, geometry: Sequence[WheelGeometry],
                    report: Report) -> list[Vec3 | None]:
        """The declared axis (wheels.roller_axes), else the modelled rollers' (the declared
        one judged against them by the angle tolerance); a wheel with neither, or whose
        roller lies (almost) along its axis, is refused at its joint."""
        if not self.model.rollers:
            return super().roller_axes(robot, geometry, report)
        w = robot.wheels
        assert isinstance(w.geometry, RollerGeometry)
        declared = w.geometry.roller_axes
        names = {g.wheel.position for g in geometry}
        for name in declared:
            if name not in names:
                report(("wheels", "roller_axes", name), f"{name} is not a wheel of "
                       f"wheels.joints ({', '.join(sorted(names))}); remove it or add the wheel")
        out: list[Vec3 | None] = []
        for g in geometry:
            name = g.wheel.position
            modelled = g.rollers.contact_axis if g.rollers else None
            if name in declared:
                t = math.radians(declared[name])
                c: Vec3 = (exact(math.cos(t)), exact(math.sin(t)), 0.0)
                if modelled is not None:
                    off = _line_angle(c, modelled)
                    if off > w.angle_tolerance:
                        report(("wheels", "roller_axes", name), f"{declared[name]:g} deg is "
                               f"{off:.3g} deg from the axis of the contact roller modelled in "
                               f"the URDF ({_heading(modelled):.6g} deg; angle_tolerance "
                               f"{w.angle_tolerance:g} deg); leave it out or correct it")
            elif modelled is not None:
                c = modelled
            else:
                report(wheel_path(g.wheel, robot), f"the URDF models no rollers on "
                       f"{g.wheel.joint}; declare the axis of its contact roller as "
                       f"wheels.roller_axes.{name} [deg from +x, anticlockwise]")
                out.append(None)
                continue
            along = abs(c[0] * g.rolling[0] + c[1] * g.rolling[1])
            if along < drives.RollerWheels.MIN_TRACTION:
                report(("wheels", "roller_axes", name) if name in declared else
                       wheel_path(g.wheel, robot), f"the contact roller of {g.wheel.joint} "
                       f"(axis {_heading(c):.6g} deg) lies within "
                       f"{drives.RollerWheels.MIN_ROLLER_ANGLE:g} deg of the wheel axis: it "
                       "cannot drive the wheel; turn the rollers (mecanum: 45 deg)")
                out.append(None)
                continue
            out.append(c)
        return out

    def directions(self, rows: Sequence[WheelRow], geometry: Sequence[WheelGeometry],
                   params: Parameters) -> list[Vec3]:
        """The contact roller's axis (rollers), else the rolling direction."""
        return [(float(row.roller[0]), float(row.roller[1]), 0.0) if row.roller is not None
                else g.rolling for row, g in zip(rows, geometry, strict=True)]

    def symbols(self, p: Symbols) -> dict[str, Any]:
        return {"r": p["wheel_rad"]}

    def rate(self, row: WheelRow, g: Symbols, twist: Sequence[Any]) -> Any:
        vx, vy, wz = twist
        (px, py), (dx, dy) = row.contact, row.rolling
        if row.roller is None:  # the omni row: c = d
            return (dx * (vx - wz * py) + dy * (vy + wz * px)) / (g["r"] * row.scale)
        cx, cy = row.roller
        return (cx * (vx - wz * py) + cy * (vy + wz * px)) / (
            g["r"] * row.scale * (cx * dx + cy * dy))

    def ideal(self, row: WheelRow, g: Symbols) -> tuple[Any, Any, tuple[Any, Any] | None]:
        return row.contact[0], row.contact[1], row.roller

    def parameters(self, robot: Robot, geometry: Sequence[WheelGeometry],
                   rows: Sequence[WheelRow], report: Report, radius: float,
                   sources: dict[str, str], measured: dict[str, float]) -> Parameters | None:
        return Parameters(radius, None, None, None, None, sources, measured)


def _heading(c: Vec3) -> float:
    """The direction of the line c, anticlockwise from +x, in [0, 180) deg."""
    return math.degrees(math.atan2(c[1], c[0])) % 180.0


def _line_angle(a: Vec3, b: Vec3) -> float:
    """The angle between the lines along a and b (unit, ground plane) [deg], 0 to 90."""
    dot = min(1.0, abs(a[0] * b[0] + a[1] * b[1]))
    return math.degrees(math.acos(dot))


class OmniKinematics(RollerWheelKinematics):
    model = drives.DRIVES["omni"]


class RollersKinematics(RollerWheelKinematics):
    model = drives.DRIVES["rollers"]


KINEMATICS: dict[str, FixedDrive] = {k.model.name: k for k in (
    MecanumKinematics(), DifferentialKinematics(), OmniKinematics(), RollersKinematics())}
assert set(KINEMATICS) == set(drives.DRIVES), "every drive of the registry has kinematics"


def kinematics(name: str) -> FixedDrive:
    return KINEMATICS[name]


# --------------------------------------------------------------------------- the function


def rates(drive: FixedDrive, rows: Sequence[WheelRow], params: Parameters,
          symbols: Symbols | None = None) -> list[ca.SX]:
    """The rows' rates in the twist symbols at `params`; `symbols` overrides geometry
    symbols (r, lx, ly, k, t) with SX symbols."""
    g = {**drive.symbols(values(drive, params)), **(symbols or {})}
    return [drive.rate(row, g, twist_symbols()) for row in rows]


def values(drive: FixedDrive, params: Parameters) -> dict[str, float]:
    """The runtime parameters of `drive` at `params`, by core::Params member."""
    out = {}
    for p in drive.runtime:
        value = getattr(params, p.field)
        assert value is not None, p.member
        out[p.member] = float(value)
    return out


def inverse(n: ca.SX) -> tuple[ca.SX, ca.SX]:
    """(adjugate, determinant) of a 1x1, 2x2 or 3x3 SX matrix, in closed form."""
    if n.shape[0] == 1:
        return ca.SX.ones(1, 1), n[0, 0]
    if n.shape[0] == 2:
        det = n[0, 0] * n[1, 1] - n[0, 1] * n[1, 0]
        adj = ca.vertcat(ca.horzcat(n[1, 1], -n[0, 1]), ca.horzcat(-n[1, 0], n[0, 0]))
        return adj, det
    cof = ca.SX(3, 3)
    for i in range(3):
        for j in range(3):
            rows = [k for k in range(3) if k != i]
            cols = [k for k in range(3) if k != j]
            minor = n[rows[0], cols[0]] * n[rows[1], cols[1]] - \
                n[rows[0], cols[1]] * n[rows[1], cols[0]]
            cof[i, j] = (-1) ** (i + j) * minor
    det = n[0, 0] * cof[0, 0] + n[0, 1] * cof[0, 1] + n[0, 2] * cof[0, 2]
    return cof.T, det


def least_squares(ik: ca.SX, columns: Sequence[int]) -> tuple[ca.SX, ca.SX, ca.SX]:
    """(FK 3 x n, normal matrix N, det N): the pseudo-inverse of `ik` on `columns`, the
    other rows 0."""
    j = ik[:, list(columns)]
    n = j.T @ j
    adj, det = inverse(n)
    fk_cols = (adj @ j.T) / det
    fk = ca.SX(3, ik.shape[0])
    for k, col in enumerate(columns):
        fk[col, :] = fk_cols[k, :]
    return fk, n, det


FIXED_FUNCTIONS = 64  # the fixed functions kept (a fleet has a few row structures)
_fixed: Recent[tuple[FixedDrive, tuple[str, ...]], ca.Function] = Recent(FIXED_FUNCTIONS)


def _row_key(row: WheelRow) -> str | None:
    """`row` as text that only an equal row has (every float by its exact repr, -0.0 apart
    from 0.0); None when a field is not a plain number, string or None (a symbol)."""
    values = tuple(getattr(row, f.name) for f in dataclasses.fields(row))
    flat = [x for v in values for x in (v if isinstance(v, tuple) else (v,))]
    if not all(type(x) in (int, float, str, type(None)) for x in flat):
        return None
    return repr(values)


def rows_key(rows: Sequence[WheelRow]) -> tuple[str, ...] | None:
    """What only equal rows share (the key of what is built from the rows alone: the fixed
    function, its view); None when a row holds a symbol."""
    keys = [_row_key(row) for row in rows]
    return None if any(k is None for k in keys) else tuple(k for k in keys if k is not None)


def fixed_function(drive: FixedDrive, rows: Sequence[WheelRow]) -> ca.Function:
    """fixed_kinematics(p[runtime]) -> (ik[n x 3], fk[3 x n]) for any number of rows.

    Built once per drive and rows (the rows are structure: signs, positions, a named
    wheel's own geometry), not per robot: variants of one layout share it, and the
    controller's code generation takes the same one derive evaluated."""
    rows_text = rows_key(rows)
    if rows_text is None:
        return _build_fixed_function(drive, rows)
    return _fixed.kept((drive, rows_text), lambda: _build_fixed_function(drive, rows))


def _build_fixed_function(drive: FixedDrive, rows: Sequence[WheelRow]) -> ca.Function:
    p = ca.SX.sym("p", len(drive.runtime))
    g = drive.symbols({r.member: p[i] for i, r in enumerate(drive.runtime)})
    twist = twist_symbols()
    ik = ca.jacobian(ca.vertcat(*(drive.rate(row, g, twist) for row in rows)),
                     ca.vertcat(*twist))
    fk, _, _ = least_squares(ik, drive.model.columns)
    return ca.Function("fixed_kinematics", [p], [ca.densify(ik), ca.densify(fk)])


def evaluate(drive: FixedDrive, rows: Sequence[WheelRow],
             params: Parameters) -> tuple[np.ndarray, np.ndarray]:
    """(IK n x 3, FK 3 x n) of the fixed function at `params`: what the controller computes."""
    v = values(drive, params)
    ik, fk = fixed_function(drive, rows)([v[r.member] for r in drive.runtime])
    return ik.full(), fk.full()  # what np.array(DM, dtype=float) returns, without its protocol
