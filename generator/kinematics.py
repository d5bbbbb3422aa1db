"""Stage 4 — wheel kinematics: the physical Jacobian from the URDF, the closed form the
generated controller uses, and the checks that prove they agree.

* Physical (CasADi SX, from Pinocchio geometry): a wheel with contact point p, signed spin
  axis a and radius r sees the contact velocity v_c = v + w x p. Differential wheel:
  rate = (v_c . d) / r with d = a x up. Mecanum wheel: no velocity along the contact roller
  axis c relative to the rollers, rate = (c . v_c) / (r c . d).
* Closed form (CasADi SX, from the description's parameters, what `core.hpp` evaluates):
  mecanum  rate_i = s_i / r (vx - rho_i k vy - sy_i (ly + k lx) wz),   k = -cot(mecanum_angle)
  diff     rate_i = s_i / r (vx - sy_i (track / 2) wz)
  with s_i = +-1 from the joint axis, sy_i = +1 on the left, rho_i = sx_i sy_i (X pattern).
  At mecanum_angle = 135 deg, k = 1 and the yaw term is the seed's `driveshaft_x -
  driveshaft_y cot(mecanum_angle)` = lx + ly. (For other angles the seed's term swaps lx
  and ly; the form above is the one that agrees with the physics.)
* Checks: closed form == physical (symbolically for the ideal layout, numerically at the
  URDF geometry and 20 random twists), Pinocchio's own contact velocities satisfy no-slip,
  FK is the pseudo-inverse and FK J = I.
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cache
from typing import Any

import casadi as ca
import numpy as np

from generator.diagnostics import Diagnostic, Severity
from generator.load import PathKey, dotted
from generator.model import Robot, Wheel
from generator.wheel_geometry import (
    GeometryError,
    Vec3,
    WheelGeometry,
    contact_slip,
    wheel_geometry,
)

Twist = tuple[float, float, float]
EXACT = 1e-9  # relative tolerance of closed form vs physical Jacobian
NO_SLIP = 1e-6  # m/s, Pinocchio cross-check
ROUND_TRIP = 1e-12
ANGLE_TOLERANCE = 0.5  # degrees, roller angle from modelled rollers vs declared


@dataclass(frozen=True)
class WheelRow:
    """The structure of one IK row, fixed at generation time."""

    position: str
    joint: str
    sign: int  # s: +1 when a positive joint rate drives forward
    sx: int  # +1 front, -1 hind (mecanum)
    sy: int  # +1 left, -1 right
    rho: int  # sx * sy: the roller diagonal of the X pattern (mecanum), else 0


@dataclass(frozen=True)
class Parameters:
    radius: float
    driveshaft_x: float | None
    driveshaft_y: float | None
    mecanum_angle: float | None
    track_width: float | None
    sources: dict[str, str] = field(default_factory=dict)  # URDF | description | default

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
class CheckResult:
    name: str
    ok: bool
    max_abs_error: float
    tolerance: float
    detail: str = ""


@dataclass(frozen=True)
class Vector:
    twist: Twist
    rates: tuple[float, ...]


@dataclass(frozen=True)
class Kinematics:
    drive: str
    geometry: tuple[WheelGeometry, ...]
    rows: tuple[WheelRow, ...]
    params: Parameters | None
    ik: tuple[tuple[float, ...], ...]  # n x 3, closed form at the effective parameters
    fk: tuple[tuple[float, ...], ...]  # 3 x n
    physical_ik: tuple[tuple[float, ...], ...]
    checks: tuple[CheckResult, ...]
    ik_vectors: tuple[Vector, ...]  # twist -> wheel rates
    fk_vectors: tuple[Vector, ...]  # wheel rates -> twist
    diagnostics: tuple[Diagnostic, ...]

    @property
    def ok(self) -> bool:
        return self.params is not None and not any(d.is_error for d in self.diagnostics)


class _Diags:
    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.items: list[Diagnostic] = []

    def add(self, path: PathKey, message: str, severity: Severity = Severity.ERROR) -> None:
        doc = self.robot.doc
        self.items.append(Diagnostic(doc.file, doc.mark(path), dotted(path), message, severity))

    @property
    def failed(self) -> bool:
        return any(d.is_error for d in self.items)


def _wheel_path(wheel: Wheel, robot: Robot) -> PathKey:
    names = robot.doc.get(("wheels", "joints", wheel.position))
    if isinstance(names, list):
        return ("wheels", "joints", wheel.position, names.index(wheel.joint))
    return ("wheels", "joints", wheel.position)


# --------------------------------------------------------------------------- parameters


def _rows(robot: Robot, geometry: Sequence[WheelGeometry]) -> tuple[WheelRow, ...]:
    rows = []
    for g in geometry:
        w = g.wheel
        sy = 1 if w.left else -1
        sx = {"LF": 1, "RF": 1, "LH": -1, "RH": -1}.get(w.position, 0)
        rho = sx * sy if robot.wheels.drive == "mecanum" else 0
        rows.append(WheelRow(w.position, w.joint, g.sign, sx, sy, rho))
    return tuple(rows)


def _mean(values: Sequence[float]) -> float:
    """Left-to-right mean, rounded: generated files must not depend on the CPU's SIMD path
    (numpy dispatches its reductions at run time), so derived values drop float noise."""
    return _exact(sum(values) / len(values))


def _exact(x: float) -> float:
    """Round to 1e-12 (a picometre, or 1e-12 rad): far below any tolerance, far above the
    last-bit differences of different floating-point summation orders."""
    return round(x, 12) + 0.0


def _mm(x: float) -> str:
    return f"{x * 1000:.1f} mm"


def _pct(x: float) -> str:
    if not abs(x) < 10.0:  # absurd mismatches (or inf/nan): no 300-digit percentages
        return "more than 1000 %"
    return f"{x * 100:.0f} %" if abs(x) >= 0.095 else f"{x * 100:.1f} %"


def _check_layout(robot: Robot, geometry: Sequence[WheelGeometry], rows: Sequence[WheelRow],
                  diags: _Diags) -> None:
    """Each wheel sits in the quadrant/side its position label says."""
    tol = robot.wheels.geometry_tolerance
    for g, row in zip(geometry, rows, strict=True):
        x, y = g.contact[0], g.contact[1]
        wrong_side = y * row.sy <= tol
        wrong_end = row.sx != 0 and x * row.sx <= tol
        if wrong_side or wrong_end:
            where = {1: "left", -1: "right"}[row.sy] if row.sx == 0 else \
                f"{'front' if row.sx > 0 else 'hind'} {'left' if row.sy > 0 else 'right'}"
            diags.add(_wheel_path(g.wheel, robot),
                      f"joint {g.wheel.joint} touches the ground at ({x:.3f}, {y:.3f}) in "
                      f"{robot.urdf.base_link}, which is not the {where} position "
                      f"{g.wheel.position}; assign the joints to the right positions")


def _urdf_radius(robot: Robot, geometry: Sequence[WheelGeometry], diags: _Diags) -> float | None:
    radii = [g.radius for g in geometry if g.radius is not None]
    if len(radii) != len(geometry):
        return None
    mean = _mean(radii)
    for g in geometry:
        assert g.radius is not None
        if abs(g.radius - mean) > robot.wheels.geometry_tolerance:
            diags.add(_wheel_path(g.wheel, robot),
                      f"wheel {g.wheel.joint} has radius {g.radius:.4f} ({g.radius_source}) but "
                      f"the others average {mean:.4f}; the IK assumes one radius: fix the URDF")
    return mean


def _mean_abs(values: Sequence[float]) -> float:
    return _mean([abs(v) for v in values])


def _symmetric(robot: Robot, geometry: Sequence[WheelGeometry], axis: int, diags: _Diags) -> float:
    mean = _mean_abs([g.contact[axis] for g in geometry])
    name = "xy"[axis]
    for g in geometry:
        if abs(abs(g.contact[axis]) - mean) > robot.wheels.geometry_tolerance:
            diags.add(_wheel_path(g.wheel, robot),
                      f"the contact point of {g.wheel.joint} is at |{name}| = "
                      f"{abs(g.contact[axis]):.4f}, the wheels average {mean:.4f}: the four "
                      f"contacts must form a rectangle centred on {robot.urdf.base_link} "
                      "(check the URDF or wheels.nominal_posture)")
    return mean


def _roller_angle(robot: Robot, geometry: Sequence[WheelGeometry], rows: Sequence[WheelRow],
                  diags: _Diags) -> float | None:
    """mecanum_angle implied by modelled rollers (None without them)."""
    angles = []
    for g, row in zip(geometry, rows, strict=True):
        if g.rollers is None:
            return None
        cx, cy = g.rollers.contact_axis[0], g.rollers.contact_axis[1]
        if abs(cx) < 1e-9:
            diags.add(_wheel_path(g.wheel, robot), f"the contact roller of {g.wheel.joint} is "
                      "parallel to the wheel axis; it cannot drive the wheel")
            return None
        angles.append(math.degrees(math.atan2(1.0, row.rho * cy / cx)))
    mean = _mean(angles)
    for g, angle in zip(geometry, angles, strict=True):
        if abs(angle - mean) > ANGLE_TOLERANCE:
            diags.add(_wheel_path(g.wheel, robot),
                      f"the rollers of {g.wheel.joint} are at {angle:.1f} deg, the others at "
                      f"{mean:.1f} deg; one wheel is mounted mirrored (X pattern: LF and RH "
                      "rollers parallel, LH and RF parallel): fix the URDF")
    return mean


def _choose(robot: Robot, diags: _Diags, key: PathKey, declared: float | None,
            urdf: float | None, what: str, effect: str) -> tuple[float | None, str]:
    """Declared values are checked against the URDF; omitted ones are taken from it."""
    tol = robot.wheels.geometry_tolerance if key[-1] != "mecanum_angle" else ANGLE_TOLERANCE
    if declared is None:
        return urdf, "URDF"
    if urdf is not None and abs(declared - urdf) > tol:
        delta = _mm(abs(declared - urdf)) if key[-1] != "mecanum_angle" \
            else f"{abs(declared - urdf):.1f} deg"
        diags.add(key, f"{declared:g} differs from the URDF {what} = {urdf:.4g} by {delta}; "
                  f"{effect}. Remove the key to use the URDF value, or fix the URDF.")
    return declared, "description"


def _parameters(robot: Robot, geometry: Sequence[WheelGeometry], rows: Sequence[WheelRow],
                diags: _Diags) -> Parameters | None:
    w = robot.wheels
    r_urdf = _urdf_radius(robot, geometry, diags)
    effect_r = "every wheel rate is " + (_pct(r_urdf / w.radius - 1) + " off"
                                         if r_urdf and w.radius else "off")
    radius, r_src = _choose(robot, diags, ("wheels", "radius"), w.radius, r_urdf,
                            "wheel radius", effect_r)
    if radius is None:
        missing = [g.wheel.joint for g in geometry if g.radius is None]
        diags.add(("wheels",), f"the URDF gives no radius for {', '.join(missing)} (no "
                  "cylinder or sphere on the wheel link, no modelled rollers); declare "
                  "wheels.radius")
        return None
    sources = {"radius": r_src}
    if w.drive == "mecanum":
        return _mecanum_parameters(robot, geometry, rows, diags, radius, sources)
    lefts = [g.contact[1] for g, row in zip(geometry, rows, strict=True) if row.sy > 0]
    rights = [g.contact[1] for g, row in zip(geometry, rows, strict=True) if row.sy < 0]
    for side, ys in (("LEFT", lefts), ("RIGHT", rights)):
        for g in geometry:
            if g.wheel.position == side and abs(g.contact[1] - _mean(ys)) > \
                    w.geometry_tolerance:
                diags.add(_wheel_path(g.wheel, robot),
                          f"the contact of {g.wheel.joint} is at y = {g.contact[1]:.4f}, the "
                          f"{side} side averages {_mean(ys):.4f}; all wheels of a side "
                          "must be on one line")
    t_urdf = _exact(_mean(lefts) - _mean(rights))
    effect_t = "the yaw column of the IK is " + (
        _pct(abs((w.track_width or t_urdf) / t_urdf - 1)) + " off")
    track, t_src = _choose(robot, diags, ("wheels", "track_width"), w.track_width, t_urdf,
                           "track width (left to right contact lines)", effect_t)
    sources["track_width"] = t_src
    return Parameters(radius, None, None, None, track, sources)


def _mecanum_parameters(robot: Robot, geometry: Sequence[WheelGeometry],
                        rows: Sequence[WheelRow], diags: _Diags, radius: float,
                        sources: dict[str, str]) -> Parameters | None:
    w = robot.wheels
    lx_urdf = _symmetric(robot, geometry, 0, diags)
    ly_urdf = _symmetric(robot, geometry, 1, diags)
    angle_urdf = _roller_angle(robot, geometry, rows, diags)
    declared_angle = robot.doc.get(("wheels", "mecanum_angle"))
    angle, a_src = _choose(robot, diags, ("wheels", "mecanum_angle"),
                           None if declared_angle is None else float(declared_angle), angle_urdf,
                           "roller angle (modelled rollers)", "the vy and yaw columns of the IK "
                           "are wrong")
    if angle is None:
        angle, a_src = w.mecanum_angle, "default"
    if abs(math.sin(math.radians(angle))) < 0.1:
        diags.add(("wheels", "mecanum_angle"), f"{angle:g} deg puts the rollers (almost) "
                  "parallel to the wheel axis; mecanum angles are typically 45 or 135")
        return None
    kappa = -1.0 / math.tan(math.radians(angle))
    if abs(kappa) < 0.1:  # the controller's make_config refuses these too
        diags.add(("wheels", "mecanum_angle"), f"{angle:g} deg puts the contact rollers "
                  "(almost) along the rolling direction: the base cannot move sideways and its "
                  "lateral velocity is unobservable; use an angle at least 6 deg from 90")
        return None
    decl_x, decl_y = w.driveshaft if w.driveshaft else (None, None)

    def yaw_effect(x: float, y: float) -> str:
        exact = ly_urdf + kappa * lx_urdf
        return f"the yaw column of the IK is {_pct(abs((y + kappa * x) / exact - 1))} off"

    lx, x_src = _choose(robot, diags, ("wheels", "driveshaft", "x"), decl_x, lx_urdf,
                        "contact point x", yaw_effect(decl_x or lx_urdf, ly_urdf))
    ly, y_src = _choose(robot, diags, ("wheels", "driveshaft", "y"), decl_y, ly_urdf,
                        "contact point y", yaw_effect(lx_urdf, decl_y or ly_urdf))
    if abs(ly_urdf + kappa * lx_urdf) < 1e-6:
        diags.add(("wheels", "mecanum_angle"), "with this roller angle and wheel layout the "
                  "wheels cannot produce a yaw rate (ly + k lx = 0)")
    sources.update(driveshaft_x=x_src, driveshaft_y=y_src, mecanum_angle=a_src)
    return Parameters(radius, lx, ly, angle, None, sources)


# --------------------------------------------------------------------------- Jacobians


@cache
def _twist_symbols() -> tuple[ca.SX, ca.SX, ca.SX]:
    return ca.SX.sym("vx"), ca.SX.sym("vy"), ca.SX.sym("wz")


def _evalf(expr: ca.SX) -> np.ndarray:
    return np.array(ca.evalf(expr), dtype=float)


def _jacobian(rates: list[ca.SX]) -> np.ndarray:
    vx, vy, wz = _twist_symbols()
    return _evalf(ca.jacobian(ca.vertcat(*rates), ca.vertcat(vx, vy, wz)))


def roller_direction(row: WheelRow, angle: float) -> Vec3:
    """Ground-projected axis of the contact roller implied by mecanum_angle (X pattern)."""
    c = np.array([1.0, row.rho / math.tan(math.radians(angle)), 0.0])
    c = c / np.linalg.norm(c)
    return (float(c[0]), float(c[1]), 0.0)


def _slip_directions(kin_rows: Sequence[WheelRow], geometry: Sequence[WheelGeometry],
                     params: Parameters, drive: str) -> list[Vec3]:
    if drive != "mecanum":
        return [g.rolling for g in geometry]
    assert params.mecanum_angle is not None
    return [g.rollers.contact_axis if g.rollers else roller_direction(row, params.mecanum_angle)
            for g, row in zip(geometry, kin_rows, strict=True)]


def physical_rates(geometry: Sequence[WheelGeometry], directions: Sequence[Vec3],
                   radius: float, drive: str) -> list[ca.SX]:
    """Wheel rates that roll without slip, from the URDF geometry (CasADi SX)."""
    vx, vy, wz = _twist_symbols()
    out = []
    for g, c in zip(geometry, directions, strict=True):
        px, py = g.contact[0], g.contact[1]
        vcx, vcy = vx - wz * py, vy + wz * px  # v + w x p
        r = g.radius if g.radius is not None else radius
        d = g.rolling
        if drive == "mecanum":
            out.append((c[0] * vcx + c[1] * vcy) / (r * (c[0] * d[0] + c[1] * d[1])))
        else:
            out.append((d[0] * vcx + d[1] * vcy) / r)
    return out


def closed_form_rates(rows: Sequence[WheelRow], params: Parameters, drive: str,
                      symbols: dict[str, Any] | None = None) -> list[ca.SX]:
    """The controller's closed form; `symbols` overrides parameters with SX symbols."""
    vx, vy, wz = _twist_symbols()
    p: dict[str, Any] = {"r": params.radius, "lx": params.driveshaft_x,
                         "ly": params.driveshaft_y, "t": params.track_width,
                         "k": params.kappa if drive == "mecanum" else None}
    p.update(symbols or {})
    out = []
    for row in rows:
        if drive == "mecanum":
            expr = vx - row.rho * p["k"] * vy - row.sy * (p["ly"] + p["k"] * p["lx"]) * wz
        else:
            expr = vx - row.sy * (p["t"] / 2) * wz
        out.append(row.sign * expr / p["r"])
    return out


def closed_form_fk(rows: Sequence[WheelRow], params: Parameters, drive: str) -> np.ndarray:
    """The controller's odometry: 3 x n, rows (vx, vy, wz)."""
    n = len(rows)
    fk = np.zeros((3, n))
    r = params.radius
    if drive == "mecanum":
        k, arm = params.kappa, params.yaw_arm
        for i, row in enumerate(rows):
            fk[0, i] = row.sign * r / 4
            fk[1, i] = -row.sign * row.rho * r / (4 * k)
            fk[2, i] = -row.sign * row.sy * r / (4 * arm)
        return fk
    assert params.track_width is not None
    for side in (1, -1):
        members = [i for i, row in enumerate(rows) if row.sy == side]
        for i in members:
            fk[0, i] = rows[i].sign * r / (2 * len(members))
            fk[2, i] = side * -rows[i].sign * r / (params.track_width * len(members))
    return fk


def _is_zero_polynomial(expr: ca.SX, variables: ca.SX, degree: int) -> bool:
    """A polynomial of at most `degree` is identically zero iff its value and derivatives up
    to `degree` vanish at the origin, and its derivative of order degree + 1 is zero."""
    origin = ca.DM.zeros(variables.numel())
    term = expr
    for _ in range(degree + 1):
        if np.any(np.abs(_evalf(ca.substitute(term, variables, origin))) > 0.0):
            return False
        term = ca.jacobian(ca.vec(term), variables)
    probe = ca.DM(np.linspace(0.3, 1.7, variables.numel()))
    return bool(np.all(_evalf(ca.substitute(term, variables, probe)) == 0.0))


@cache
def symbolic_identity(drive: str) -> CheckResult:
    """For the ideal layout (a rectangle; symbols r, lx, ly, k, track) the closed form equals
    the physical no-slip rate, for every position and both axis signs: r (physical - closed)
    is a zero polynomial in (vx, vy, wz, lx, ly, k, track)."""
    vx, vy, wz = _twist_symbols()
    lx, ly, k, t = (ca.SX.sym(n) for n in ("lx", "ly", "k", "t"))
    variables = ca.vertcat(vx, vy, wz, lx, ly, k, t)
    failed = []
    for position, sx, sy in (("LF", 1, 1), ("LH", -1, 1), ("RF", 1, -1), ("RH", -1, -1)):
        for sign in (1, -1):
            rho = sx * sy if drive == "mecanum" else 0
            row = WheelRow(position, position, sign, sx, sy, rho)
            px, py = sx * lx, sy * (ly if drive == "mecanum" else t / 2)
            vcx, vcy = vx - wz * py, vy + wz * px  # v + w x p
            if drive == "mecanum":
                cx, cy = 1, -rho * k  # unnormalised contact roller axis: its norm cancels
                r_phys = (cx * vcx + cy * vcy) / (cx * sign)  # d = (sign, 0)
            else:
                r_phys = sign * vcx
            dummy = Parameters(1.0, 1.0, 1.0, 135.0, 1.0)
            r_closed = closed_form_rates([row], dummy, drive,  # r = 1: the rate times r
                                         {"r": 1, "lx": lx, "ly": ly, "k": k, "t": t})[0]
            if not _is_zero_polynomial(r_phys - r_closed, variables, 3):
                failed.append(f"{position} (s = {sign})")
    detail = ("r (physical - closed form) is the zero polynomial for every position and axis "
              "sign") if not failed else f"differs for {', '.join(failed)}"
    return CheckResult("closed_form_symbolic_identity", not failed, 0.0 if not failed else 1.0,
                       0.0, detail)


# --------------------------------------------------------------------------- checks


def _max_rel(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    scale = max(float(np.max(np.abs(b))) if b.size else 0.0, 1e-300)
    return err, err / scale


def _twists(robot: Robot, n: int, seed: int) -> list[Twist]:
    lim = robot.wheels.twist_limits
    rng = random.Random(seed)
    return [(rng.uniform(-lim.x, lim.x), rng.uniform(-lim.y, lim.y), rng.uniform(-lim.z, lim.z))
            for _ in range(n)]


def _dot(matrix: np.ndarray, vector: Sequence[float]) -> tuple[float, ...]:
    """matrix @ vector summed left to right in Python floats (reproducible bit for bit)."""
    return tuple(sum((float(a) * float(b) for a, b in zip(row, vector, strict=True)), 0.0)
                 for row in matrix)


def _ik_at(ik: np.ndarray, twist: Twist) -> np.ndarray:
    return np.asarray(_dot(ik, twist))


def _checks(robot: Robot, rows: Sequence[WheelRow], geometry: Sequence[WheelGeometry],
            params: Parameters, ik: np.ndarray, phys: np.ndarray, fk: np.ndarray,
            directions: list[Vec3]) -> list[CheckResult]:
    drive = robot.wheels.drive
    out = [symbolic_identity(drive)]
    err, rel = _max_rel(ik, phys)
    out.append(CheckResult("closed_form_equals_physical", rel <= EXACT, err, EXACT,
                           "max |J_closed - J_physical| relative to max |J|"))
    samples = _twists(robot, 20, seed=1)
    worst = max(float(np.max(np.abs(_ik_at(ik, t) - _ik_at(phys, t)))) for t in samples)
    scale = max(float(np.max(np.abs(_ik_at(phys, t)))) for t in samples)
    out.append(CheckResult("closed_form_equals_physical_20_twists", worst <= EXACT * scale,
                           worst / scale, EXACT, "20 random twists within twist_limits, "
                           "relative to the largest wheel rate"))
    motions = [(t, [float(x) for x in _ik_at(ik, t)]) for t in _twists(robot, 5, seed=2)]
    slip = max(abs(e) for e in contact_slip(robot, list(geometry), directions, motions))
    out.append(CheckResult("pinocchio_no_slip", slip <= NO_SLIP, slip, NO_SLIP,
                           "contact-point velocity along the no-slip direction, Pinocchio frame "
                           "Jacobians, 5 random twists"))
    target = np.eye(3) if drive == "mecanum" else np.diag([1.0, 0.0, 1.0])
    fk_err = float(np.max(np.abs(fk @ ik - target)))
    out.append(CheckResult("fk_times_ik_is_identity", fk_err <= ROUND_TRIP, fk_err, ROUND_TRIP,
                           "FK J = I (mecanum); identity on (vx, wz) (differential)"))
    pinv = np.linalg.pinv(ik)
    if drive == "mecanum":
        pinv_err = float(np.max(np.abs(fk - pinv)))
    else:  # per side average: equals the pseudo-inverse on the (vx, wz) columns
        pinv_err = float(np.max(np.abs(fk[[0, 2]] - np.linalg.pinv(ik[:, [0, 2]]))))
    out.append(CheckResult("fk_is_least_squares_pseudo_inverse", pinv_err <= 1e-9, pinv_err,
                           1e-9, "closed-form FK vs numpy pinv of the closed-form IK"))
    trip = max(float(np.max(np.abs(fk @ _ik_at(ik, t) - target @ np.asarray(t))))
               for t in samples)
    out.append(CheckResult("round_trip_twist_rates_twist", trip <= ROUND_TRIP, trip, ROUND_TRIP,
                           "twist -> rates -> twist over 20 random twists"))
    return out


def _diagnose_mismatch(robot: Robot, rows: Sequence[WheelRow], geometry: Sequence[WheelGeometry],
                       ik: np.ndarray, phys: np.ndarray, diags: _Diags) -> None:
    """Name the wheel and the column when the closed form does not match the physics."""
    scale = float(np.max(np.abs(phys)))
    for i, g in enumerate(geometry):
        bad = [name for j, name in enumerate(("vx", "vy", "wz"))
               if abs(ik[i, j] - phys[i, j]) > EXACT * scale]
        if not bad:
            continue
        flipped = all(abs(ik[i, j] + phys[i, j]) <= EXACT * scale for j in range(3) if
                      abs(phys[i, j]) > EXACT * scale)
        cause = "its row has the opposite sign (the joint axis and the wheel position " \
            "disagree)" if flipped else f"columns {', '.join(bad)} differ " \
            f"(closed {np.round(ik[i], 4).tolist()} vs URDF {np.round(phys[i], 4).tolist()})"
        diags.add(_wheel_path(g.wheel, robot), f"the IK row of {g.wheel.joint} does not match "
                  f"the URDF: {cause}; check the geometry keys, wheels.mecanum_angle and the URDF")


def _vectors(robot: Robot, ik: np.ndarray, fk: np.ndarray) -> tuple[list[Vector], list[Vector]]:
    lim = robot.wheels.twist_limits
    lateral = robot.wheels.drive == "mecanum"
    vy = lim.y if lateral else 0.0
    twists: list[Twist] = [(0.0, 0.0, 0.0), (lim.x, 0.0, 0.0), (0.0, vy, 0.0), (0.0, 0.0, lim.z),
                           (-0.5 * lim.x, 0.0, 0.5 * lim.z)]
    twists += [(x, y if lateral else 0.0, z) for x, y, z in _twists(robot, 5, seed=3)]
    ik_vectors = [Vector(t, _dot(ik, t)) for t in twists]
    n = ik.shape[0]
    unit_rates = [tuple(1.0 if j == i else 0.0 for j in range(n)) for i in range(n)]
    rates = [*unit_rates, *(v.rates for v in ik_vectors[1:6])]
    fk_vectors = []
    for r in rates:
        vx, vy, wz = _dot(fk, r)
        fk_vectors.append(Vector((vx, vy, wz), tuple(r)))
    return ik_vectors, fk_vectors


def _tuples(m: np.ndarray) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(float(x) for x in row) for row in m)


def derive(robot: Robot) -> Kinematics:
    """Geometry, parameters, closed-form IK/FK, checks and test vectors of `robot`'s wheels."""
    diags = _Diags(robot)
    drive = robot.wheels.drive
    empty = Kinematics(drive, (), (), None, (), (), (), (), (), (), ())
    if not robot.wheels.has_ik:
        return empty
    try:
        geometry = wheel_geometry(robot)
    except GeometryError as exc:
        diags.add(("wheels", "joints"), f"cannot read the wheel geometry from the URDF: {exc}")
        return Kinematics(drive, (), (), None, (), (), (), (), (), (), tuple(diags.items))
    rows = _rows(robot, geometry)
    for g, row in zip(geometry, rows, strict=True):
        if row.sign < 0:
            diags.add(_wheel_path(g.wheel, robot), f"joint {g.wheel.joint} spins about "
                      f"{_axis_name(g.axis)}; its IK row is negated (handled automatically)",
                      Severity.INFO)
    before = len(diags.items)
    _check_layout(robot, geometry, rows, diags)
    # A wheel at the wrong position makes every derived parameter meaningless: stop here.
    params = None if len(diags.items) > before else _parameters(robot, geometry, rows, diags)
    if params is None:
        return Kinematics(drive, tuple(geometry), rows, params, (), (), (), (), (), (),
                          tuple(diags.items))
    directions = _slip_directions(rows, geometry, params, drive)
    ik = _jacobian(closed_form_rates(rows, params, drive))
    phys = _jacobian(physical_rates(geometry, directions, params.radius, drive))
    fk = closed_form_fk(rows, params, drive)
    checks = _checks(robot, rows, geometry, params, ik, phys, fk, directions)
    if not diags.failed:
        _diagnose_mismatch(robot, rows, geometry, ik, phys, diags)
        for c in checks:
            if not c.ok and c.name != "closed_form_equals_physical_20_twists":
                diags.add(("wheels",), f"kinematic check {c.name} failed: max error "
                          f"{c.max_abs_error:.3g} > {c.tolerance:.3g} ({c.detail})")
    ik_vectors, fk_vectors = _vectors(robot, ik, fk)
    return Kinematics(drive, tuple(geometry), rows, params, _tuples(ik), _tuples(fk),
                      _tuples(phys), tuple(checks), tuple(ik_vectors), tuple(fk_vectors),
                      tuple(diags.items))


def _axis_name(axis: Vec3) -> str:
    names = ("x", "y", "z")
    i = int(np.argmax(np.abs(axis)))
    if abs(abs(axis[i]) - 1.0) < 1e-9:
        return ("-" if axis[i] < 0 else "+") + names[i]
    return f"({axis[0]:.3f}, {axis[1]:.3f}, {axis[2]:.3f})"
