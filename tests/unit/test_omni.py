"""The omni drive (generator/model/drives.py Omni, generator/kinematics/drives.py
OmniKinematics) on robots/kiwi, against ros2_controllers' omni_wheel_drive_controller."""

from __future__ import annotations

import numpy as np
import pytest
from examples import ROOT

from generator.kinematics.derive import Kinematics, conditioning, lost_direction
from generator.pipeline import describe

# ros2_controllers' omni_wheel_drive_controller for three wheels equally spaced, the first on
# +x (wheel_offset 0), robot_radius 0.5, wheel_radius 0.1: its wheel rates for the twist
# (vx, vy, wz) = (1, 1, 1), its wheels listed anticlockwise from +x. Its positive wheel rate
# moves the contact clockwise about the centre.
REFERENCE_RATES = (-15.0, 8.660254037844386, -8.660254037844386)
# The mapping to robots/kiwi: its row order is that controller's wheel order, and its joint
# axes point outward, for which a positive rate also moves the contact clockwise (sign +1).
ROW_OF_REFERENCE_WHEEL = (0, 1, 2)  # FRONT, LEFT, RIGHT
SIGN = (1.0, 1.0, 1.0)


@pytest.fixture(scope="module")
def kiwi() -> Kinematics:
    described = describe(ROOT / "robots" / "kiwi")
    assert described.ok and described.kinematics is not None
    return described.kinematics


def test_the_kiwi_agrees_with_omni_wheel_drive_controller(kiwi: Kinematics) -> None:
    rates = np.array(kiwi.ik) @ np.array([1.0, 1.0, 1.0])
    mapped = [SIGN[i] * rates[row] for i, row in enumerate(ROW_OF_REFERENCE_WHEEL)]
    assert mapped == pytest.approx(REFERENCE_RATES, abs=1e-9)


def test_the_kiwi_is_proved_and_well_conditioned(kiwi: Kinematics) -> None:
    assert all(c.ok for c in kiwi.checks), [c.name for c in kiwi.checks if not c.ok]
    ik, fk = np.array(kiwi.ik), np.array(kiwi.fk)
    assert np.max(np.abs(fk @ ik - np.eye(3))) < 1e-12
    assert conditioning(ik, (0, 1, 2)) == pytest.approx(1.0)
    assert [r.position for r in kiwi.rows] == ["FRONT", "LEFT", "RIGHT"]


def test_unequal_spacing_follows_the_physics() -> None:
    """Rows d . (v + w x p) / r: one wheel moved and turned, one larger."""
    wheels = [((0.5, 0.0), 0.0, 0.1), ((-0.2, 0.4), 2.0, 0.1), ((-0.3, -0.35), 4.5, 0.12)]
    ik = np.array([[np.sin(t), -np.cos(t), -(x * np.cos(t) + y * np.sin(t))] for (x, y), t, _
                   in wheels]) / np.array([[r] for *_, r in wheels])
    assert lost_direction(ik, (0, 1, 2)) == ""
    assert 0.0 < conditioning(ik, (0, 1, 2)) < 1.0


def test_parallel_wheels_lose_a_direction() -> None:
    along_y = np.array([[0.0, -10.0, -5.0], [0.0, -10.0, 2.0], [0.0, -10.0, 3.0]])
    assert "twist vx" in lost_direction(along_y, (0, 1, 2))
    collinear = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    assert "twist wz" in lost_direction(collinear, (0, 1, 2))


def test_an_ill_conditioned_layout_names_the_twist_it_barely_sees() -> None:
    """Two wheels rolling along y almost on one line through the centre (yaw arms 0.5 and
    0.51 m), one along x: N = J^T J = [[100, 0, 0], [0, 200, 101], [0, 101, 51.01]], so
    det N / prod diag N = 100 / (100 * 200 * 51.01); the twist (0, -0.505, 1) moves the wheels
    by only 0.05 rad/s."""
    ik = np.array([[0.0, -10.0, -5.0], [0.0, -10.0, -5.1], [10.0, 0.0, 0.0]])
    assert conditioning(ik, (0, 1, 2)) == pytest.approx(100.0 / (100.0 * 200.0 * 51.01),
                                                        rel=1e-12)
    assert "the twist -0.505 vy + 1 wz (conditioning 9.8e-05 of J^T J < 0.01)" in \
        lost_direction(ik, (0, 1, 2))
