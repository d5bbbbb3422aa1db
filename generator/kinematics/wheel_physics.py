"""The no-slip physics of one wheel, symbolic in the twist and in the wheel's geometry.

A wheel touching the ground at p = (px, py) in base_link, radius r, rolling direction d (the
contact velocity direction of a positive joint rate, unit, in the ground plane) sees the
contact velocity v_c = v + w x p of the base twist (vx, vy, wz). It rolls without slip when

* differential (a plain wheel):   rate = (d . v_c) / r
* mecanum (the contact roller, axis c, turns freely; nothing may slip along c):
                                  rate = (c . v_c) / (r c . d)

Every argument may be a number or a CasADi SX expression, so the same functions give the
physical Jacobian at the URDF geometry, its sensitivity to that geometry (the tolerance of
the comparison with the closed form), and — with p, d, c built from joint positions — the
kinematics of wheels on legs.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache, lru_cache
from typing import Any

import casadi as ca
import numpy as np

Scalar = Any  # float or ca.SX


def contact_velocity(px: Scalar, py: Scalar, vx: Scalar, vy: Scalar, wz: Scalar) \
        -> tuple[Scalar, Scalar]:
    """Planar velocity of the ground point p of a base moving with twist (vx, vy, wz)."""
    return vx - wz * py, vy + wz * px


def no_slip_rate(px: Scalar, py: Scalar, radius: Scalar, rolling: Sequence[Scalar],
                 roller: Sequence[Scalar] | None, twist: Sequence[Scalar]) -> Scalar:
    """The joint rate of a wheel that rolls without slip (mecanum when `roller` is given:
    the ground-plane axis of its contact roller)."""
    vcx, vcy = contact_velocity(px, py, *twist)
    if roller is None:
        return (rolling[0] * vcx + rolling[1] * vcy) / radius
    return (roller[0] * vcx + roller[1] * vcy) / (
        radius * (roller[0] * rolling[0] + roller[1] * rolling[1]))


def no_slip_rates(px: Sequence[float], py: Sequence[float], radius: Sequence[float],
                  rolling: Sequence[Sequence[float]], roller: Sequence[Sequence[float]] | None,
                  twist: Sequence[ca.SX]) -> ca.SX:
    """The column of `no_slip_rate` of each wheel at numeric geometry (a number per wheel in
    each argument; `roller` None: no contact rollers), every wheel's expression the one
    `no_slip_rate` builds for it: `_rates(n)` called with the numbers and the twist symbols
    replays its operations on them one by one, which simplifies zeros and ones and folds
    numbers as building the expression directly does; the denominators are computed in
    Python floats there as here. One CasADi call instead of a few operations per wheel."""
    if not px:
        return ca.SX(0, 1)
    if roller is None:
        direction, scale = rolling, [float(r) for r in radius]
    else:
        direction = roller
        scale = [r * (c[0] * d[0] + c[1] * d[1])
                 for r, d, c in zip(radius, rolling, roller, strict=True)]
    geometry = np.array([[float(x), float(y), float(d[0]), float(d[1]), float(k)]
                         for x, y, d, k in zip(px, py, direction, scale, strict=True)])
    return _rates(len(geometry))(ca.SX(geometry), *twist)


@lru_cache(maxsize=16)
def _rates(n: int) -> ca.Function:
    """The no-slip rates of n wheels from their geometry (n x 5: px, py, the direction that
    must not slip, the denominator: r, or r (c . d) with rollers) and the twist, in
    `no_slip_rate`'s operations and order (a few sizes of robots: bounded)."""
    geometry = ca.SX.sym("g", n, 5)
    vx, vy, wz = (ca.SX.sym(name) for name in ("vx", "vy", "wz"))
    px, py, dx, dy, scale = (geometry[:, i] for i in range(5))
    vcx, vcy = contact_velocity(px, py, vx, vy, wz)
    return ca.Function("no_slip_rates", [geometry, vx, vy, wz],
                       [(dx * vcx + dy * vcy) / scale])


def row_sensitivity(px: float, py: float, radius: float, rolling: Sequence[float],
                    roller: Sequence[float] | None) -> np.ndarray:
    """|d row / d g| (3 x 5): how the Jacobian row (d rate / d (vx, vy, wz)) of a wheel moves
    with its geometry g = (px, py, radius, rolling direction angle, roller axis angle) [m, rad],
    at the given geometry. The last column is 0 for a wheel without a contact roller."""
    beta = float(np.arctan2(rolling[1], rolling[0]))
    gamma = float(np.arctan2(roller[1], roller[0])) if roller is not None else 0.0
    value = _sensitivity(roller is not None)(px, py, radius, beta, gamma)
    return np.asarray(np.abs(np.array(value, dtype=float)))


def row_sensitivities(px: Sequence[float], py: Sequence[float], radius: Sequence[float],
                      rolling: Sequence[Sequence[float]],
                      roller: Sequence[Sequence[float]] | None) -> list[np.ndarray]:
    """`row_sensitivity` of each wheel (a number per wheel in each argument; `roller` None: no
    contact rollers) from one call of the function: given a column per wheel, CasADi
    evaluates it once per column, as a call per wheel would."""
    if not px:
        return []
    beta = [float(np.arctan2(d[1], d[0])) for d in rolling]
    gamma = [float(np.arctan2(c[1], c[0])) for c in roller] if roller is not None else \
        [0.0] * len(beta)
    columns = (ca.DM([[float(v) for v in values]]) for values in (px, py, radius, beta, gamma))
    value = np.array(_sensitivity(roller is not None)(*columns), dtype=float)  # 3 x 5n
    return [np.abs(value[:, 5 * i:5 * i + 5]) for i in range(len(beta))]


@cache
def _sensitivity(mecanum: bool) -> ca.Function:
    """d row / d g as a CasADi function of (px, py, radius, beta, gamma), built once."""
    px, py, r, beta, gamma = (ca.SX.sym(n) for n in ("px", "py", "r", "beta", "gamma"))
    twist = ca.SX.sym("t", 3)
    d = (ca.cos(beta), ca.sin(beta))
    c = (ca.cos(gamma), ca.sin(gamma)) if mecanum else None
    rate = no_slip_rate(px, py, r, d, c, list(ca.vertsplit(twist)))
    row = ca.jacobian(rate, twist)  # linear in the twist: independent of it
    sens = ca.jacobian(ca.vec(row), ca.vertcat(px, py, r, beta, gamma))
    sens = ca.substitute(sens, twist, ca.DM.zeros(3))
    return ca.Function("row_sensitivity", [px, py, r, beta, gamma], [sens])
