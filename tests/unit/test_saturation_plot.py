"""generator/render/saturation_plot.py: the saturation case the generated README draws (a twist
at twice the binding wheel's limit, scaled vs each wheel clamped) and its exact SE(2) paths."""

from __future__ import annotations

import math

import pytest
from examples import ROOT, view

from generator.pipeline import describe
from generator.render.saturation_plot import SaturationCase, pose_after

WHEELED = ("hexacar", "kiwi", "octocar", "omnicar", "omniquad", "skidsteer")
EPS = 4 * 2.0 ** -52  # a few roundings of products and sums of order-one terms


def _case(robot: str) -> tuple[SaturationCase, list[list[float]], list[float]]:
    v = view(robot)
    case = v.saturation_case
    kin = describe(ROOT / "robots" / robot).kinematics
    assert case is not None and kin is not None
    ik = [[float(x) for x in row] for row in kin.ik]
    limits = [float(w.saturation_limit) for w in v.wheels]
    return case, ik, limits


@pytest.mark.parametrize("robot", WHEELED)
def test_the_binding_wheel_is_asked_for_twice_its_limit(robot: str) -> None:
    case, ik, limits = _case(robot)
    asked = [sum(r[c] * case.commanded[c] for c in range(3)) for r in ik]
    worst = max(abs(w) / lim for w, lim in zip(asked, limits, strict=True))
    assert abs(worst - 2.0) <= 2.0 * EPS
    scaled = [sum(r[c] * case.scaled[c] for c in range(3)) for r in ik]
    assert all(abs(w) <= lim * (1 + EPS) for w, lim in zip(scaled, limits, strict=True))


@pytest.mark.parametrize("robot", WHEELED)
def test_scaling_keeps_the_direction_and_the_curvature(robot: str) -> None:
    case, _, _ = _case(robot)
    assert case.scaled == tuple(c / 2.0 for c in case.commanded)  # exact: a power of two
    assert case.heading(case.scaled) == case.heading(case.commanded)
    assert case.curvature(case.scaled) == case.curvature(case.commanded)


def test_clamping_each_wheel_bends_the_mecanum_and_the_omni_paths() -> None:
    """The omnicar's (1, 1, 1) twist: clamped, the curvature drops by 17.46 % (the C++
    GoogleTest of the wheel saturation measures the same 17.5 % on the same twist); the kiwi's
    heading turns from 45 to 30 degrees."""
    car, _, _ = _case("omnicar")
    assert car.heading(car.clamped) == pytest.approx(45.0, abs=1e-9)  # symmetric: two wheels
    assert 1 - car.curvature(car.clamped) / car.curvature(car.commanded) == pytest.approx(
        0.174577, abs=1e-6)
    kiwi, _, _ = _case("kiwi")
    assert kiwi.heading(kiwi.clamped) == pytest.approx(30.0, abs=1e-9)


def test_the_exact_path_closes_a_full_turn_and_is_continuous_at_no_rotation() -> None:
    t = (0.7, -0.3, 1.3)
    x, y = pose_after(t, 2 * math.pi / t[2])
    assert math.hypot(x, y) <= 1e-15  # sin/cos of 2 pi: one rounding each
    # a quarter turn: the closed form of the arc
    x, y = pose_after((1.0, 0.0, 1.0), math.pi / 2)
    assert (x, y) == pytest.approx((1.0, 1.0), abs=1e-15)
    # below the series threshold the straight line; just above it the arc agrees to O(th)
    assert pose_after((1.0, 2.0, 0.0), 3.0) == (3.0, 6.0)
    near = pose_after((1.0, 2.0, 1e-9), 3.0)
    assert near == pytest.approx((3.0, 6.0), abs=1e-8)


def test_no_case_without_a_drive() -> None:
    assert view("quadruped").saturation_case is None
