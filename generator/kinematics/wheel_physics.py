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
from functools import cache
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
                  twist: Sequence[ca.SX]) -> list[ca.SX]:
    """`no_slip_rate` of each wheel at numeric geometry (a number per wheel in each argument;
    `roller` None: no contact rollers), built as one SX column: CasADi applies each operation
    element by element, so every wheel's expression is the one `no_slip_rate` builds for it
    (the same operations on the same numbers, the same simplifications of zeros and ones; the
    denominators are computed in Python floats there as here), in a few operations instead of
    a few per wheel."""
    if not px:
        return []
    vx, vy, wz = twist
    vcx = vx - wz * ca.DM([float(y) for y in py])
    vcy = vy + wz * ca.DM([float(x) for x in px])
    if roller is None:
        direction, scale = rolling, [float(r) for r in radius]
    else:
        direction = roller
        scale = [r * (c[0] * d[0] + c[1] * d[1])
                 for r, d, c in zip(radius, rolling, roller, strict=True)]
    num = ca.DM([float(d[0]) for d in direction]) * vcx + \
        ca.DM([float(d[1]) for d in direction]) * vcy
    return ca.vertsplit(num / ca.DM(scale))


def row_sensitivity(px: float, py: float, radius: float, rolling: Sequence[float],
                    roller: Sequence[float] | None) -> np.ndarray:
    """|d row / d g| (3 x 5): how the Jacobian row (d rate / d (vx, vy, wz)) of a wheel moves
    with its geometry g = (px, py, radius, rolling direction angle, roller axis angle) [m, rad],
    at the given geometry. The last column is 0 for a wheel without a contact roller."""
    beta = float(np.arctan2(rolling[1], rolling[0]))
    gamma = float(np.arctan2(roller[1], roller[0])) if roller is not None else 0.0
    value = _sensitivity(roller is not None)(px, py, radius, beta, gamma)
    return np.asarray(np.abs(np.array(value, dtype=float)))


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
