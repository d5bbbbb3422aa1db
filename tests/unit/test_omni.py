"""The omni drive (generator/model/drives.py Omni, generator/kinematics/drives.py
OmniKinematics) on robots/kiwi, against ros2_controllers' omni_wheel_drive_controller."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from examples import ROOT
from exports import OmniExport, omni_export

from generator.kinematics.derive import Kinematics, conditioning, lost_direction
from generator.pipeline import describe

# ros2_controllers' omni_wheel_drive_controller (compute_and_set_wheel_velocities): N wheels
# equally spaced anticlockwise, wheel i at theta_i = 2 pi i / N + wheel_offset, one
# robot_radius R and wheel_radius r:
#   rate_i = (sin(theta_i) vx - cos(theta_i) vy - R wz) / r
# (its positive wheel rate moves the contact clockwise about the centre). For three wheels,
# the first on +x (wheel_offset 0), R = 0.5, r = 0.1, the twist (1, 1, 1):
REFERENCE_RATES = (-15.0, 8.660254037844386, -8.660254037844386)


def reference_rates(n: int, offset: float, robot_radius: float, wheel_radius: float,
                    twist: tuple[float, float, float]) -> list[float]:
    vx, vy, wz = twist
    return [(math.sin(2 * math.pi * i / n + offset) * vx
             - math.cos(2 * math.pi * i / n + offset) * vy - robot_radius * wz) / wheel_radius
            for i in range(n)]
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
    assert reference_rates(3, 0.0, 0.5, 0.1, (1.0, 1.0, 1.0)) == pytest.approx(REFERENCE_RATES,
                                                                             abs=1e-12)
    # kiwi's rows are its URDF's (exact() rounds them to 1e-12; over r = 0.1, times |twist|)
    assert mapped == pytest.approx(REFERENCE_RATES, abs=1e-9)


@pytest.mark.parametrize(("n", "offset_deg", "robot_radius", "wheel_radius"), [
    (4, 0.0, 0.2, 0.02),  # the controller's own test configuration
    (5, 18.0, 0.3, 0.05),
])
def test_equally_spaced_layouts_agree_with_omni_wheel_drive_controller(
        n: int, offset_deg: float, robot_radius: float, wheel_radius: float,
        tmp_path: Path) -> None:
    """The same convention for N wheels, from a URDF written here (axes outward, as in that
    controller: the same wheel order, sign +1), numbers unrounded."""
    export = OmniExport(angles=tuple(offset_deg + 360.0 * i / n for i in range(n)),
                        distance=robot_radius, hub_radius=wheel_radius, digits=15)
    omni_export(tmp_path, export)
    described = describe(tmp_path)
    assert described.ok and described.kinematics is not None
    twist = (0.4, -0.7, 1.3)
    rates = np.array(described.kinematics.ik) @ np.array(twist)
    expected = reference_rates(n, math.radians(offset_deg), robot_radius, wheel_radius, twist)
    assert list(rates) == pytest.approx(expected, abs=1e-9)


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


def test_wheels_of_different_radii_keep_their_ratios(tmp_path: Path) -> None:
    """Each row over its own radius: wheel_rad is the mean (the runtime parameter scales all
    wheels); a declared radius scales them too, and is judged against the URDF's mean."""
    export = OmniExport(hub_radii=(0.04, 0.05, 0.06))
    omni_export(tmp_path, export)
    described = describe(tmp_path)
    assert described.ok and described.kinematics is not None
    kin = described.kinematics
    assert kin.params is not None and kin.params.radius == pytest.approx(0.05, abs=1e-12)
    assert [r.scale for r in kin.rows] == pytest.approx([0.8, 1.0, 1.2], abs=1e-12)
    expected = [export.row(i, export.wheel_radius(i)) for i in range(3)]
    assert np.max(np.abs(np.asarray(kin.ik) - np.asarray(expected))) < 1e-9
    assert all(c.ok for c in kin.checks)
    description = tmp_path / "robot.yaml"
    description.write_text(description.read_text() + "  radius: 0.0505\n", encoding="utf-8")
    declared = describe(tmp_path)
    assert declared.ok and declared.kinematics is not None
    # 0.0505 scales every wheel: rate = row / (0.0505 * ratio), 1 % below the URDF's
    assert np.asarray(declared.kinematics.ik) == pytest.approx(
        np.asarray(kin.ik) * 0.05 / 0.0505, abs=1e-9)
    warnings = [d.message for d in declared.diagnostics if d.severity.name == "WARNING"]
    assert warnings == ["0.0505 differs from the URDF wheel radius = 0.05 by 500 µm "
                        "(wheel3_joint: 600 µm); every wheel rate is 0.99 % off; within "
                        "wheels.geometry_tolerance (1.0 mm)"]
