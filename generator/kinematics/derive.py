"""Stage 4 — wheel kinematics: the physical Jacobian from the URDF, the fixed-geometry IK/FK
the generated controller evaluates, and the checks that prove they agree.

* Physical (CasADi SX, from Pinocchio geometry, generator.kinematics.wheel_physics): a wheel with
  contact point p, signed spin axis a and radius r sees the contact velocity v_c = v + w x p.
  Differential wheel: rate = (v_c . d) / r with d = a x up. Mecanum wheel: no velocity along
  the contact roller axis c relative to the rollers, rate = (c . v_c) / (r c . d).
* Closed form (each drive's no-slip rows in generator.kinematics.drives, CasADi SX of the
  runtime parameters; `core/kinematics.hpp` evaluates their CasADi-generated C, IK and its
  least-squares FK, for any number of wheels):
  mecanum  rate_i = s_i / r (vx - rho_i k vy - sy_i (ly + k lx) wz),   k = -cot(mecanum_angle)
  diff     rate_i = s_i / r (vx - sy_i (track / 2) wz)
  omni, rollers (named wheels anywhere)  rate_i = (c_i . v_c) / (r s_i (c_i . d_i)), c_i = d_i
           for omni, the wheel's contact roller axis for rollers
  with s_i = +-1 from the joint axis, sy_i = +1 on the left, rho_i = sx_i sy_i (X pattern).
  At mecanum_angle = 135 deg, k = 1 and the yaw term is the seed's `driveshaft_x -
  driveshaft_y cot(mecanum_angle)` = lx + ly. (For other angles the seed's term swaps lx
  and ly; the form above is the one that agrees with the physics.)
* Checks: identities are exact — closed form == physical symbolically for the ideal layout,
  Pinocchio's own contact velocities satisfy no-slip for the physical rates, FK is the
  pseudo-inverse and FK J = I. Comparisons of the closed form with the URDF (its Jacobian, 20
  random twists, Pinocchio's slip for the IK's rates) accept what the geometry and angle
  tolerances allow (generator.kinematics.tolerances), and each wheel's deviation from the IK
  layout is named there: a warning within the tolerance, an error beyond.
"""

from __future__ import annotations

import dataclasses
import random
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache, lru_cache
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from generator.base.diagnostics import Diagnostic, Severity
from generator.kinematics import posture as pk
from generator.kinematics.drives import (
    FixedDrive,
    Parameters,
    WheelRow,
    choose,
    evaluate,
    kinematics,
    mean,
    twist_symbols,
    wheel_path,
)
from generator.kinematics.drives import rates as drive_rates
from generator.kinematics.posture import PostureModel, Proof
from generator.kinematics.tolerances import (
    PARAMETER,
    IkLayout,
    deviations,
    findings,
    jacobian_tolerance,
)
from generator.kinematics.wheel_geometry import (
    GeometryError,
    Vec3,
    WheelGeometry,
    contact_point,
    contact_slip,
    implausible,
    wheel_geometry,
    with_radius,
)
from generator.kinematics.wheel_physics import no_slip_rate, no_slip_rates
from generator.model.robot import Robot
from generator.source import meshes
from generator.source.load import PathKey, dotted

Twist = tuple[float, float, float]
NO_SLIP = 1e-6  # m/s, Pinocchio vs the CasADi physics at the same geometry (an identity)
ROUND_TRIP = 1e-12


@dataclass(frozen=True)
class CheckResult:
    name: str
    ok: bool
    max_abs_error: float
    tolerance: float
    detail: str = ""
    derived: bool = False  # a comparison with the URDF: tolerance from the declared ones

    @property
    def tolerance_text(self) -> str:
        if self.derived:
            return "wheels.geometry_tolerance, angle_tolerance"
        return f"{self.tolerance:.0e}" if self.tolerance else "exact"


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
    ik_vectors: tuple[Vector, ...]  # twist -> wheel rates, of the controller's IK
    fk_vectors: tuple[Vector, ...]  # wheel rates -> twist, of the controller's FK
    diagnostics: tuple[Diagnostic, ...]
    posture: PostureModel | None = None  # wheels.kinematics: posture
    proof: Proof | None = None  # J(q) vs Pinocchio at random postures
    # n x 3: how far the URDF's physics may be from the closed form per entry (tolerance model)
    bound: tuple[tuple[float, ...], ...] = ()
    # What the controller evaluates when it starts: the closed form in fixed mode, J(q_nominal)
    # from the URDF chains in posture mode (they differ within `bound` on a CAD export).
    controller_ik: tuple[tuple[float, ...], ...] = ()
    controller_fk: tuple[tuple[float, ...], ...] = ()
    # Every mesh file looked up for the geometry: an input of the robot (its manifest).
    mesh_files: tuple[Path, ...] = ()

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


# --------------------------------------------------------------------------- parameters


def _rows(drive: FixedDrive, geometry: Sequence[WheelGeometry], radius: float = 1.0,
          rollers: Sequence[Vec3 | None] | None = None) -> tuple[WheelRow, ...]:
    return tuple(drive.row(g, radius, c)
                 for g, c in zip(geometry, rollers or [None] * len(geometry), strict=True))


AXIS_NAMES = ("vx", "vy", "wz")


def conditioning(ik: np.ndarray, columns: Sequence[int]) -> float:
    """det N / prod diag N of N = J^T J on the observable columns: 1 for orthogonal columns,
    0 when they are dependent; the posture kinematics' measure, scale-free per column."""
    n = ik[:, list(columns)].T @ ik[:, list(columns)]  # two copies: gemm, not syrk of one
    diagonal = float(np.multiply.reduce(np.diagonal(n)))  # np.prod(np.diag(n))
    return float(np.linalg.det(n)) / diagonal if diagonal > 0.0 else 0.0


def lost_direction(ik: np.ndarray, columns: Sequence[int], rollers: bool = False) -> str:
    """Why the layout cannot produce every observable twist component ("" when it can): the
    twist direction the wheels do not see, by the conditioning the posture kinematics use
    (`rollers`: the rows are the contact rollers' axes, not the rolling directions)."""
    measure = conditioning(ik, columns)
    if measure >= pk.ILL_CONDITIONED:
        return ""
    j = ik[:, list(columns)]
    norms = np.linalg.norm(j, axis=0)
    names = [AXIS_NAMES[c] for c in columns]
    if np.any(norms <= 1e-12):
        lost = " and ".join(n for n, v in zip(names, norms, strict=True) if v <= 1e-12)
    else:
        _, vectors = np.linalg.eigh((j / norms).T @ (j / norms))
        v = vectors[:, 0] / norms  # the smallest eigenvalue's, in twist units
        v = v / v[int(np.argmax(np.abs(v)))]
        lost = " + ".join(f"{x:.3g} {n}" for x, n in zip(v, names, strict=True)
                          if abs(x) > 1e-3).replace("+ -", "- ")
    rows, fix = ("contact rollers", "rollers in the URDF (or wheels.roller_axes)") if rollers \
        else ("rolling directions", "wheels in the URDF")
    return (f"the wheels cannot produce or observe the twist {lost} (conditioning "
            f"{measure:.3g} of J^T J < {pk.ILL_CONDITIONED:g}): their {rows} and positions "
            f"leave it unconstrained; turn or move the {fix}")


def _check_layout(robot: Robot, geometry: Sequence[WheelGeometry], rows: Sequence[WheelRow],
                  diags: _Diags) -> None:
    """Each wheel sits in the quadrant/side its position label says."""
    tol = robot.wheels.geometry_tolerance
    for g, row in zip(geometry, rows, strict=True):
        if row.sy == 0:  # a freely named wheel (omni): anywhere the URDF puts it
            continue
        x, y = g.contact[0], g.contact[1]
        wrong_side = y * row.sy <= tol
        wrong_end = row.sx != 0 and x * row.sx <= tol
        if wrong_side or wrong_end:
            where = {1: "left", -1: "right"}[row.sy] if row.sx == 0 else \
                f"{'front' if row.sx > 0 else 'hind'} {'left' if row.sy > 0 else 'right'}"
            diags.add(wheel_path(g.wheel, robot),
                      f"joint {g.wheel.joint} touches the ground at ({x:.3f}, {y:.3f}) in "
                      f"{robot.urdf.base_link}, which is not the {where} position "
                      f"{g.wheel.position}; assign the joints to the right positions")


def _urdf_radius(geometry: Sequence[WheelGeometry]) -> float | None:
    """The mean measured radius (each wheel's deviation from the IK's is judged later)."""
    radii = [g.radius for g in geometry if g.radius is not None]
    return mean(radii) if len(radii) == len(geometry) else None


def _radius(robot: Robot, geometry: Sequence[WheelGeometry], diags: _Diags,
            measured: dict[str, float]) -> tuple[float, str] | None:
    """The radius the IK uses and its source; None (with an error) when there is none."""
    radius, r_src = choose(robot.wheels.radius, _urdf_radius(geometry), "radius", measured)
    if radius is None:
        missing = [g.wheel.joint for g in geometry if g.radius is None]
        diags.add(("wheels",), f"the URDF gives no radius for {', '.join(missing)} (no "
                  "cylinder or sphere on the wheel link or its rollers, no usable mesh); "
                  "declare wheels.radius")
        return None
    return radius, r_src


# --------------------------------------------------------------------------- Jacobians


def _evalf(expr: ca.SX) -> np.ndarray:
    return np.array(ca.evalf(expr), dtype=float)


def _jacobian(rates: list[ca.SX] | ca.SX) -> np.ndarray:
    """d rates / d (vx, vy, wz) of a list of rates or a column of them."""
    vx, vy, wz = twist_symbols()
    column = rates if isinstance(rates, ca.SX) else ca.vertcat(*rates)
    return _evalf(ca.jacobian(column, ca.vertcat(vx, vy, wz)))


def slip_directions(kin_rows: Sequence[WheelRow], geometry: Sequence[WheelGeometry],
                    params: Parameters, drive: str) -> list[Vec3]:
    """Per wheel, the ground-plane direction that must not slip: the rolling direction, or
    for mecanum the contact roller axis (modelled rollers, else mecanum_angle's X pattern)."""
    return kinematics(drive).directions(kin_rows, geometry, params)


def physical_rates(geometry: Sequence[WheelGeometry], directions: Sequence[Vec3],
                   radius: float, drive: str) -> ca.SX:
    """Wheel rates that roll without slip, from the URDF geometry (a CasADi SX column)."""
    rollers = kinematics(drive).model.rollers
    assert len(directions) == len(geometry)
    return no_slip_rates([g.contact[0] for g in geometry], [g.contact[1] for g in geometry],
                         [g.radius if g.radius is not None else radius for g in geometry],
                         [g.rolling for g in geometry], directions if rollers else None,
                         twist_symbols())


def closed_form_rates(rows: Sequence[WheelRow], params: Parameters, drive: str,
                      symbols: dict[str, Any] | None = None) -> list[ca.SX]:
    """The controller's IK rows; `symbols` overrides geometry symbols with SX symbols."""
    return drive_rates(kinematics(drive), rows, params, symbols)


def closed_form_fk(rows: Sequence[WheelRow], params: Parameters, drive: str) -> np.ndarray:
    """The controller's odometry: 3 x n, rows (vx, vy, wz), from its CasADi function."""
    return evaluate(kinematics(drive), rows, params)[1]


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
    vx, vy, wz = twist_symbols()
    lx, ly, k, t = (ca.SX.sym(n) for n in ("lx", "ly", "k", "t"))
    variables = ca.vertcat(vx, vy, wz, lx, ly, k, t)
    failed = []
    kind = kinematics(drive)
    symbols = {"r": 1, "lx": lx, "ly": ly, "k": k, "t": t}
    ends = {1: "front ", 0: "middle ", -1: "hind "}
    spots = dict.fromkeys([(sx, sy) for sy in (1, -1) for sx in (1, -1)]  # the rectangle
                          + list(kind.model.positions.values()))  # and the drive's own
    corners = [(f"{ends[sx]}{'left' if sy > 0 else 'right'}", sx, sy) for sx, sy in spots]
    for position, sx, sy in corners:
        for sign in (1, -1):
            row = kind.ideal_row(position, sign, sx, sy, symbols)
            # r = 1, d = (sign, 0); the contact roller axis unnormalised: its norm cancels
            px, py, roller = kind.ideal(row, symbols)
            r_phys = no_slip_rate(px, py, 1, (sign, 0), roller, (vx, vy, wz))
            dummy = Parameters(1.0, 1.0, 1.0, 135.0, 1.0)
            r_closed = closed_form_rates([row], dummy, drive, symbols)[0]  # r = 1: rate * r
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


def _twists(robot: Robot, n: int, seed: int, disabled: float = 0.0) -> list[Twist]:
    """`n` random twists within the limits; an axis disabled by a limit of 0 is sampled
    within `disabled` instead (the checks exercise every column of the kinematics)."""
    lim = robot.wheels.twist_limits
    return list(_twist_samples(lim.x, lim.y, lim.z, n, seed, disabled))


@lru_cache(maxsize=64)
def _twist_samples(lim_x: float, lim_y: float, lim_z: float, n: int, seed: int,
                   disabled: float) -> tuple[Twist, ...]:
    """`_twists` of these limits: a function of its numbers alone, kept (variants of a fleet
    share their limits; a few seeds and counts per set)."""
    x, y, z = (v if v > 0 else disabled for v in (lim_x, lim_y, lim_z))
    rng = random.Random(seed)
    return tuple((rng.uniform(-x, x), rng.uniform(-y, y), rng.uniform(-z, z)) for _ in range(n))


def _dot(matrix: np.ndarray, vector: Sequence[float]) -> tuple[float, ...]:
    """matrix @ vector summed left to right in Python floats (reproducible bit for bit)."""
    return tuple(_dot_each(matrix, [vector])[0].tolist())


def _dot_each(matrix: np.ndarray, vectors: Sequence[Sequence[float]]) -> np.ndarray:
    """Row k: matrix @ vectors[k], each entry its products summed left to right from 0.0, as
    `sum(map(operator.mul, row, vector), 0.0)` in Python floats sums them: elementwise
    IEEE products and sums are the same numbers in numpy, one array operation per column
    instead of a Python loop per entry (reproducible bit for bit, no BLAS)."""
    rows = np.asarray(matrix, dtype=float)
    # a vector of another length cannot take the matrix's shape: ValueError
    v = np.array(vectors, dtype=float).reshape(len(vectors), rows.shape[1])
    products = v[:, None, :] * rows[None, :, :]  # [k, i, j] = vectors[k][j] * matrix[i, j]
    total = np.zeros((len(vectors), rows.shape[0]))
    for j in range(rows.shape[1]):
        total = total + products[:, :, j]
    return total


def _worst(errors: np.ndarray, bounds: np.ndarray) -> tuple[bool, float, float]:
    """(all within their bounds, the error and the bound where error / bound is largest)."""
    assert np.shape(errors) == np.shape(bounds)
    if not errors.size:
        return True, 0.0, 0.0
    size = np.abs(errors)
    i = int(np.argmax(size / np.maximum(bounds, 1e-300)))  # the first largest, flat
    return bool(np.all(size <= bounds)), float(size.flat[i]), float(np.asarray(bounds).flat[i])


def _checks(robot: Robot, geometry: Sequence[WheelGeometry], radius: float, ik: np.ndarray,
            phys: np.ndarray, phys_rates: ca.SX, fk: np.ndarray, directions: list[Vec3],
            tol: np.ndarray) -> list[CheckResult]:
    """Identities are exact; comparisons with the URDF use `tol`, the closed form's allowed
    distance from the URDF physics (tolerances.jacobian_tolerance)."""
    drive = robot.wheels.drive
    out = [symbolic_identity(drive)]
    ok, err, bound = _worst(ik - phys, tol)
    out.append(CheckResult("closed_form_equals_physical", ok, err, bound,
                           "|J_closed - J_URDF| per entry, within the effect of the geometry "
                           "and angle tolerances", derived=True))
    samples = _twists(robot, 20, seed=1, disabled=1.0)
    at_samples = _dot_each(ik, samples)  # the IK's rates, a row per twist
    errors = at_samples - _dot_each(phys, samples)
    sampled = [np.array(rates) for rates in at_samples]
    bounds = np.array([tol @ np.abs(np.asarray(t)) for t in samples])
    ok, err, bound = _worst(errors, bounds)
    out.append(CheckResult("closed_form_equals_physical_20_twists", ok, err, bound,
                           "20 random twists within twist_limits, per wheel rate [rad/s]",
                           derived=True))
    twists = _twists(robot, 5, seed=2, disabled=1.0)
    phys_fn = ca.Function("phys", list(twist_symbols()), [phys_rates])
    # one call for the 5 twists: a column each, every one evaluated as a call of its own
    at_twists = np.array(phys_fn(*(ca.DM([[t[i] for t in twists]]) for i in range(3))))
    physical = [(t, [float(x) for x in at_twists[:, k]]) for k, t in enumerate(twists)]
    closed = list(zip(twists, _dot_each(ik, twists).tolist(), strict=True))
    # one Pinocchio model for both: the URDF physics' rates, then the IK's
    both = np.array(contact_slip(robot, list(geometry), directions, physical + closed))
    slip, closed_slip = both[:both.size // 2], both[both.size // 2:]
    out.append(CheckResult("pinocchio_no_slip_physics", bool(np.all(np.abs(slip) <= NO_SLIP)),
                           float(np.max(np.abs(slip))), NO_SLIP,
                           "the URDF physics' rates leave the contact points of Pinocchio's "
                           "model without slip, 5 random twists [m/s]"))
    slip_bounds = np.concatenate([_slip_bounds(geometry, directions, tol, t, drive, radius)
                                  for t in twists])
    ok, err, bound = _worst(closed_slip, slip_bounds)
    out.append(CheckResult("pinocchio_no_slip", ok, err, bound,
                           "the IK's rates, contact-point velocity along the no-slip direction "
                           "in Pinocchio's model, 5 random twists [m/s]", derived=True))
    columns = list(kinematics(drive).model.columns)
    target = np.diag([1.0 if c in columns else 0.0 for c in range(3)])
    fk_err = float(np.max(np.abs(fk @ ik - target)))
    out.append(CheckResult("fk_times_ik_is_identity", fk_err <= ROUND_TRIP, fk_err, ROUND_TRIP,
                           "FK J = I (mecanum); identity on (vx, wz) (differential)"))
    # the pseudo-inverse on the observable columns; the FK's other rows are 0
    pinv = np.zeros_like(fk)
    pinv[columns] = np.linalg.pinv(ik[:, columns])
    pinv_err = float(np.max(np.abs(fk - pinv)))
    out.append(CheckResult("fk_is_least_squares_pseudo_inverse", pinv_err <= 1e-9, pinv_err,
                           1e-9, "closed-form FK vs numpy pinv of the closed-form IK"))
    # target @ t is t on the observable columns and a zero elsewhere (products with 1 and 0
    # are exact): the masked twists, whose zeros may differ only in sign, which abs drops
    observed = np.array(samples, dtype=float) * np.diag(target)
    trip = float(np.max(np.abs(np.array([fk @ rates for rates in sampled]) - observed)))
    out.append(CheckResult("round_trip_twist_rates_twist", trip <= ROUND_TRIP, trip, ROUND_TRIP,
                           "twist -> rates -> twist over 20 random twists"))
    return out


def _slip_bounds(geometry: Sequence[WheelGeometry], directions: Sequence[Vec3], tol: np.ndarray,
                 twist: Twist, drive: str, radius: float) -> np.ndarray:
    """Slip speed [m/s] a rate error of tol . |twist| causes: r (c . d) per wheel."""
    out = []
    rollers = kinematics(drive).model.rollers
    size = np.abs(np.asarray(twist))
    for g, c, row in zip(geometry, directions, tol, strict=True):
        r = g.radius if g.radius is not None else radius
        d = g.rolling
        gain = r * abs(c[0] * d[0] + c[1] * d[1]) if rollers else r
        out.append(gain * float(row.dot(size)))  # row @ size: the same dot function
    return np.array(out)


def _diagnose_mismatch(robot: Robot, geometry: Sequence[WheelGeometry], ik: np.ndarray,
                       phys: np.ndarray, tol: np.ndarray, diags: _Diags) -> None:
    """Name the wheel and the column when the closed form does not match the physics."""
    for i, g in enumerate(geometry):
        bad = [name for j, name in enumerate(("vx", "vy", "wz"))
               if abs(ik[i, j] - phys[i, j]) > tol[i, j]]
        if not bad:
            continue
        flipped = all(abs(ik[i, j] + phys[i, j]) <= tol[i, j] for j in range(3) if
                      abs(phys[i, j]) > tol[i, j])
        cause = "its row has the opposite sign (the joint axis and the wheel position " \
            "disagree)" if flipped else f"columns {', '.join(bad)} differ " \
            f"(closed {np.round(ik[i], 4).tolist()} vs URDF {np.round(phys[i], 4).tolist()})"
        diags.add(wheel_path(g.wheel, robot), f"the IK row of {g.wheel.joint} does not match "
                  f"the URDF: {cause}; check the geometry keys, wheels.mecanum_angle and the URDF")


def _vectors(robot: Robot, ik: np.ndarray, fk: np.ndarray) -> tuple[list[Vector], list[Vector]]:
    lim = robot.wheels.twist_limits
    lateral = kinematics(robot.wheels.drive).model.holonomic
    vy = lim.y if lateral else 0.0
    twists: list[Twist] = [(0.0, 0.0, 0.0), (lim.x, 0.0, 0.0), (0.0, vy, 0.0), (0.0, 0.0, lim.z),
                           (-0.5 * lim.x, 0.0, 0.5 * lim.z)]
    twists += [(x, y if lateral else 0.0, z) for x, y, z in _twists(robot, 5, seed=3)]
    ik_vectors = [Vector(t, tuple(rates))
                  for t, rates in zip(twists, _dot_each(ik, twists).tolist(), strict=True)]
    n = ik.shape[0]
    unit_rates = [tuple(1.0 if j == i else 0.0 for j in range(n)) for i in range(n)]
    rates = [*unit_rates, *(v.rates for v in ik_vectors[1:6])]
    fk_vectors = [Vector((vx, vy, wz), tuple(r))
                  for r, (vx, vy, wz) in zip(rates, _dot_each(fk, rates).tolist(), strict=True)]
    return ik_vectors, fk_vectors


def _rounded(m: np.ndarray) -> np.ndarray:
    """12 significant digits: the last bits of a CasADi evaluation may differ between
    machines, the generated test vectors must not."""
    return np.array([[float(f"{x:.12g}") for x in row] for row in m], dtype=float)


def _tuples(m: np.ndarray) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(float(x) for x in row) for row in m)


def derive(robot: Robot) -> Kinematics:
    """Geometry, parameters, closed-form IK/FK, checks and test vectors of `robot`'s wheels."""
    with meshes.recording() as read:
        kin = _derive(robot)
    return dataclasses.replace(kin, mesh_files=tuple(dict.fromkeys(read)))


def _derive(robot: Robot) -> Kinematics:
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
    kind = kinematics(drive)
    rows = _rows(kind, geometry)
    for g, row in zip(geometry, rows, strict=True):
        if row.sign < 0 and not kind.model.named:  # named wheels: the URDF's direction
            diags.add(wheel_path(g.wheel, robot), f"joint {g.wheel.joint} spins about "
                      f"{_axis_name(g.axis)}; its IK row is negated (handled automatically)",
                      Severity.INFO)
    _mesh_problems(robot, geometry, diags)
    _fallbacks(robot, geometry, diags)
    _implausible_wheels(robot, geometry, diags)
    _check_layout(robot, geometry, rows, diags)
    # A wheel at the wrong position makes every derived parameter meaningless: stop here.
    measured: dict[str, float] = {}
    chosen = None if diags.failed else _radius(robot, geometry, diags, measured)
    params = None
    if chosen is not None:
        geometry = [with_radius(g, chosen[0]) for g in geometry]
        # now with each wheel's contact and radius: its ratio to the URDF's mean (a declared
        # radius scales every wheel; without URDF radii, the declared one is every wheel's)
        rollers = kind.roller_axes(robot, geometry, diags.add)
        rows = _rows(kind, geometry, _urdf_radius(geometry) or chosen[0], rollers)
        if not diags.failed:  # a wheel without a usable roller has no row
            params = kind.parameters(robot, geometry, rows, diags.add, chosen[0],
                                     {"radius": chosen[1]}, measured)
    if params is None:
        return Kinematics(drive, tuple(geometry), rows, params, (), (), (), (), (), (),
                          tuple(diags.items))
    _judge_deviations(robot, geometry, rows, params, diags)
    directions = slip_directions(rows, geometry, params, drive)
    ik, fk = evaluate(kind, rows, params)  # the controller's function
    lost = lost_direction(ik, kind.model.columns, any(r.roller is not None for r in rows))
    if lost:
        diags.add(("wheels", "joints"), lost)
        return Kinematics(drive, tuple(geometry), rows, params, (), (), (), (), (), (),
                          tuple(diags.items))
    phys_rates = physical_rates(geometry, directions, params.radius, drive)
    phys = _jacobian(phys_rates)
    tol = jacobian_tolerance(robot, geometry, directions, params.radius)
    checks = _checks(robot, geometry, params.radius, ik, phys, phys_rates, fk, directions, tol)
    if not diags.failed:
        _diagnose_mismatch(robot, geometry, ik, phys, tol, diags)
        for c in checks:
            if not c.ok and c.name != "closed_form_equals_physical_20_twists":
                diags.add(("wheels",), f"kinematic check {c.name} failed: max error "
                          f"{c.max_abs_error:.3g} > {c.tolerance:.3g} ({c.detail})")
    posture = proof = None
    controller_ik, controller_fk = ik, fk
    if robot.wheels.kinematics == "posture" and not diags.failed:
        posture, proof, posture_checks = posture_kinematics_of(robot, geometry, rows,
                                                               directions, params, ik, tol,
                                                               diags)
        checks += posture_checks
        if posture is not None:
            nominal = posture.evaluate({})
            controller_ik, controller_fk = _rounded(nominal.ik), _rounded(nominal.fk)
    ik_vectors, fk_vectors = _vectors(robot, controller_ik, controller_fk)
    return Kinematics(drive, tuple(geometry), rows, params, _tuples(ik), _tuples(fk),
                      _tuples(phys), tuple(checks), tuple(ik_vectors), tuple(fk_vectors),
                      tuple(diags.items), posture, proof, _tuples(tol), _tuples(controller_ik),
                      _tuples(controller_fk))


def _mesh_problems(robot: Robot, geometry: Sequence[WheelGeometry], diags: _Diags) -> None:
    """One warning per mesh file that could not be used, at the first wheel using it."""
    links: dict[str, list[str]] = {}
    first: dict[str, WheelGeometry] = {}
    for g in geometry:
        for link, problem in g.problems:
            links.setdefault(problem, []).append(link)
            first.setdefault(problem, g)
    for problem, users in links.items():
        g = first[problem]
        used = f"link {users[0]}" if len(users) == 1 else \
            f"{len(users)} links: {users[0]}, ..., {users[-1]}"
        then = "the declared wheels.radius is used" if robot.wheels.radius is not None else \
            "the radius comes from the wheel's primitive shapes" if g.radius is not None else \
            "make the file available or declare wheels.radius"
        diags.add(wheel_path(g.wheel, robot), f"{problem} (the mesh of {used}); {then}",
                  Severity.WARNING)


def _fallbacks(robot: Robot, geometry: Sequence[WheelGeometry], diags: _Diags) -> None:
    """A wheel whose radius does not come from its rollers, at its link in the URDF."""
    for g in geometry:
        if g.fallback:
            link = robot.facts.joints[g.wheel.joint].child
            diags.items.append(robot.facts.located(
                f"link {link}", f"link[{link}]", f"wheel joint {g.wheel.joint}: {g.fallback}",
                Severity.WARNING))


def _implausible_wheels(robot: Robot, geometry: Sequence[WheelGeometry], diags: _Diags) -> None:
    """Radius and position bounds, at the wheel joint in the URDF."""
    for g in geometry:
        joint = g.wheel.joint
        for error, message in implausible(g):
            diags.items.append(robot.facts.located(
                f"joint {joint}", f"joint[{joint}]", f"wheel joint {joint}: {message}",
                Severity.ERROR if error else Severity.WARNING))


_KEY_OF: dict[str, PathKey] = {
    "radius": ("wheels", "radius"), "driveshaft_x": ("wheels", "driveshaft", "x"),
    "driveshaft_y": ("wheels", "driveshaft", "y"), "track_width": ("wheels", "track_width"),
    "mecanum_angle": ("wheels", "mecanum_angle")}


def _judge_deviations(robot: Robot, geometry: Sequence[WheelGeometry], rows: Sequence[WheelRow],
                      params: Parameters, diags: _Diags) -> None:
    """A warning or an error per quantity whose wheels deviate from the IK layout: at the
    key when the IK value is declared, else at the worst wheel."""
    layout = IkLayout(robot.wheels.drive, params.radius, params.driveshaft_x,
                      params.driveshaft_y, params.mecanum_angle, params.track_width,
                      params.sources)
    found = deviations(robot, geometry, [row.rho for row in rows], layout,
                       [row.sx for row in rows])
    for f in findings(found, layout, robot, geometry, params.measured):
        path = _KEY_OF[PARAMETER[f.quantity][0]] if f.declared else \
            wheel_path(f.worst.wheel, robot)
        diags.add(path, f.message, Severity.ERROR if f.error else Severity.WARNING)


def _axis_name(axis: Vec3) -> str:
    names = ("x", "y", "z")
    i = max(range(3), key=lambda k: abs(axis[k]))  # np.argmax(np.abs(axis)): the first largest
    if abs(abs(axis[i]) - 1.0) < 1e-9:
        return ("-" if axis[i] < 0 else "+") + names[i]
    return f"({axis[0]:.3f}, {axis[1]:.3f}, {axis[2]:.3f})"


# --------------------------------------------------------------------------- posture mode

POSTURE_EXACT = 1e-9  # J(q) from the expressions vs Pinocchio, and vs the closed form
PROOF_POSTURES = 100
PROOF_SEED = 2026


def posture_kinematics_of(robot: Robot, geometry: Sequence[WheelGeometry],
                          rows: Sequence[WheelRow], directions: Sequence[Vec3],
                          params: Parameters, ik: np.ndarray, tol: np.ndarray, diags: _Diags) \
        -> tuple[PostureModel | None, Proof | None, list[CheckResult]]:
    """wheels.kinematics: posture — the symbolic J(q), its proof against Pinocchio at random
    postures within the URDF limits, and the conditioning of every posture target. Each wheel
    keeps its IK row's radius ratio (`rows`: wheels of different radii on legs)."""
    scales = [row.scale for row in rows]
    try:
        model = pk.build(robot, geometry, directions, params.radius, scales)
    except pk.ChainError as exc:
        diags.add(("wheels", "kinematics"), f"the wheel chains cannot be made symbolic: {exc}; "
                  "use kinematics: fixed")
        return None, None, []
    if not model.chain_joints:
        diags.add(("wheels", "kinematics"), "posture: no joint of `joints` moves a wheel, so "
                  "J(q) is constant; use kinematics: fixed")
        return None, None, []
    for joint in sorted({j for _, j in model.held}):
        wheels = ", ".join(w for w, j in model.held if j == joint)
        value = robot.nominal_posture.get(joint, 0.0)
        diags.add(("wheels", "kinematics"), f"joint {joint} moves {wheels} but is not in "
                  f"`joints`: J(q) holds it at {value:g} (its nominal value); add it to `joints` "
                  "if it is actuated and measured", Severity.WARNING)
    nominal = model.evaluate({})
    # The same physics from the fixed geometry (Pinocchio at the nominal posture), at the
    # controller's radius (wheel_rad times each wheel's ratio): an identity. The closed form
    # differs from it by what the geometry tolerances accept (rounded CAD angles, a not quite
    # rectangular layout).
    same_radius = [dataclasses.replace(g, radius=params.radius * s, contact=contact_point(
        g.center, g.up, params.radius * s)) for g, s in zip(geometry, scales, strict=True)]
    reference = _jacobian(physical_rates(same_radius, directions, params.radius,
                                         robot.wheels.drive))
    scale = max(1.0, float(np.max(np.abs(reference))))
    at_nominal = float(np.max(np.abs(nominal.ik - reference))) / scale
    closed_ok, closed_err, closed_bound = _worst(nominal.ik - ik, tol)
    proof = pk.prove(robot, model, [*(t.joints for t in pk.posture_targets(robot)),
                                    *pk.random_postures(robot, PROOF_POSTURES, PROOF_SEED)])
    checks = [
        CheckResult("posture_nominal_equals_urdf_physics", at_nominal <= POSTURE_EXACT,
                    at_nominal, POSTURE_EXACT, "J(q_nominal) from the chains vs the no-slip "
                    "physics of the fixed geometry, relative"),
        CheckResult("posture_nominal_equals_closed_form", closed_ok, closed_err, closed_bound,
                    "J(q_nominal) vs the fixed closed form, within the effect of the geometry "
                    "and angle tolerances", derived=True),
        CheckResult("posture_contacts_equal_pinocchio", proof.contact_error <= POSTURE_EXACT,
                    proof.contact_error, POSTURE_EXACT,
                    f"{proof.postures} postures (targets + {PROOF_POSTURES} random), m"),
        CheckResult("posture_no_slip_pinocchio", proof.slip_error <= POSTURE_EXACT,
                    proof.slip_error, POSTURE_EXACT,
                    f"{proof.postures} postures, m/s per unit twist"),
        CheckResult("posture_fk_times_ik_is_identity", proof.fk_error <= POSTURE_EXACT,
                    proof.fk_error, POSTURE_EXACT, f"{proof.postures} postures"),
    ]
    for c in checks:
        if not c.ok:
            diags.add(("wheels", "kinematics"), f"kinematic check {c.name} failed: max error "
                      f"{c.max_abs_error:.3g} > {c.tolerance:.3g} ({c.detail})")
    _judge_posture_targets(robot, model, diags)
    return model, proof, checks


def _judge_posture_targets(robot: Robot, model: PostureModel, diags: _Diags) -> None:
    """A posture target where J(q) is ill-conditioned would stop the wheels there: refused."""
    for target in pk.posture_targets(robot):
        ev = model.evaluate(target.joints)
        if model.ill_conditioned(ev.conditioning):
            lx, ly = ev.arms()
            diags.add(target.path, f"the wheels are ill-conditioned at this target: "
                      f"conditioning {ev.conditioning:.3g} < {model.guard:.3g} (1 % of the "
                      f"nominal posture's {model.nominal_conditioning:.3g}; contacts at mean |x| "
                      f"{lx:.3f} m, |y| {ly:.3f} m): the controller would stop the wheels "
                      "there; move the target so that the wheels are not in a line")
