"""The no-slip physics of the wheels: the rates of many wheels built as one CasADi column are
each wheel's own expression, bit for bit (the physical Jacobian and the checks' evaluations
of the URDF physics come from them)."""

from __future__ import annotations

import random

import casadi as ca
import numpy as np
import pytest

from generator.kinematics.drives import twist_symbols
from generator.kinematics.wheel_physics import (
    _rates,
    no_slip_rate,
    no_slip_rates,
    row_sensitivities,
    row_sensitivity,
)

SPECIAL = (0.0, -0.0, 1.0, -1.0, 0.5)  # the numbers CasADi simplifies or that sign a zero


def _bits(expr: list[ca.SX] | ca.SX, twist: tuple[ca.SX, ca.SX, ca.SX],
          twists: list[tuple[float, float, float]]) -> tuple[bytes, bytes]:
    """The Jacobian (evalf) and the values at `twists` (a Function), as bytes: -0.0 != 0.0."""
    column = expr if isinstance(expr, ca.SX) else ca.vertcat(*expr)
    jac = np.array(ca.evalf(ca.jacobian(column, ca.vertcat(*twist))), dtype=float)
    f = ca.Function("rates", list(twist), [column])
    values = np.array([np.array(f(*t), dtype=float).ravel() for t in twists])
    return jac.tobytes(), values.tobytes()


@pytest.mark.parametrize("rollers", [False, True])
def test_rates_of_many_wheels_are_each_wheels_own_expression(rollers: bool) -> None:
    rng = random.Random(11)

    def number() -> float:
        return rng.choice(SPECIAL) if rng.random() < 0.3 else rng.uniform(-2.0, 2.0)

    for _ in range(150):
        n = rng.randint(1, 6)
        px, py = [number() for _ in range(n)], [number() for _ in range(n)]
        radius = [rng.choice((1.0, 0.05, rng.uniform(0.01, 0.5))) for _ in range(n)]
        rolling = [(number(), number(), 0.0) for _ in range(n)]
        roller = [(number(), number(), 0.0) for _ in range(n)] if rollers else None
        twist = twist_symbols()
        alone = [no_slip_rate(px[i], py[i], radius[i], rolling[i],
                              roller[i] if roller is not None else None, twist)
                 for i in range(n)]
        together = no_slip_rates(px, py, radius, rolling, roller, twist)
        assert [str(e) for e in ca.vertsplit(together)] == [str(e) for e in alone]
        twists = [(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.choice((0.0, rng.uniform(-1, 1))))
                  for _ in range(5)]
        assert _bits(together, twist, twists) == _bits(alone, twist, twists)


def test_rates_follow_the_geometry() -> None:
    # a plain wheel at (0.2, 0.3) rolling along +x, r = 0.1: rate = (vx - 0.3 wz) / 0.1; moved
    # to y = 0.4 its yaw column changes, and a contact roller at 45 deg adds a vy column
    # (the second is a hit of the function kept per number of wheels, the first a miss)
    _rates.cache_clear()
    twist = twist_symbols()
    jac = _bits(no_slip_rates([0.2], [0.3], [0.1], [(1.0, 0.0, 0.0)], None, twist), twist,
                [])[0]
    # (to the last bits of CasADi's derivative: the exact tests are the ones above)
    assert np.frombuffer(jac).tolist() == pytest.approx([10.0, 0.0, -3.0], abs=1e-12)
    moved = _bits(no_slip_rates([0.2], [0.4], [0.1], [(1.0, 0.0, 0.0)], None, twist), twist,
                  [])[0]
    assert np.frombuffer(moved).tolist() == pytest.approx([10.0, 0.0, -4.0], abs=1e-12)
    assert (_rates.cache_info().misses, _rates.cache_info().hits) == (1, 1)
    c = 0.5 ** 0.5
    mecanum = no_slip_rates([0.2], [0.3], [0.1], [(1.0, 0.0, 0.0)], [(c, c, 0.0)], twist)
    row = np.frombuffer(_bits(mecanum, twist, [])[0]).tolist()
    assert row == pytest.approx([10.0, 10.0, -1.0], abs=1e-12)
    assert no_slip_rates([], [], [], [], None, twist).shape == (0, 1)


@pytest.mark.parametrize("rollers", [False, True])
def test_sensitivities_of_many_wheels_are_each_wheels_own(rollers: bool) -> None:
    # the tolerance model's d row / d geometry from one call with a column per wheel: each
    # wheel's numbers bit for bit, and another geometry gives other numbers
    rng = random.Random(12)

    def number() -> float:
        return rng.choice(SPECIAL) if rng.random() < 0.25 else rng.uniform(-2.0, 2.0)

    for _ in range(100):
        n = rng.randint(1, 7)
        px, py = [number() for _ in range(n)], [number() for _ in range(n)]
        radius = [rng.uniform(0.01, 0.5) for _ in range(n)]
        rolling = [(number(), number()) for _ in range(n)]
        roller = [(number(), number()) for _ in range(n)] if rollers else None
        together = row_sensitivities(px, py, radius, rolling, roller)
        alone = [row_sensitivity(px[i], py[i], radius[i], rolling[i],
                                 roller[i] if roller is not None else None) for i in range(n)]
        assert [s.tobytes() for s in together] == [s.tobytes() for s in alone]
    moved = row_sensitivities([0.2, 0.2], [0.3, 0.4], [0.1, 0.1], [(1.0, 0.0)] * 2, None)
    assert moved[0].tolist() != moved[1].tolist()
    assert row_sensitivities([], [], [], [], None) == []
