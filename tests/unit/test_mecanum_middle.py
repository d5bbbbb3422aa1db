"""Six-wheel mecanum (generator/model/drives.py Mecanum: a middle pair LM, RM next to the four
corners) on robots/hexacar: the drive class owns the positions, the middle rows follow the
physics, the layout is judged by the conditioning the posture kinematics use."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from examples import ROOT

from generator.kinematics.derive import Kinematics, conditioning, symbolic_identity
from generator.kinematics.drives import kinematics
from generator.kinematics.wheel_physics import no_slip_rate
from generator.model import drives
from generator.pipeline import describe


@pytest.fixture(scope="module")
def hexacar() -> Kinematics:
    described = describe(ROOT / "robots" / "hexacar")
    assert described.ok and described.kinematics is not None
    return described.kinematics


def test_the_drive_class_owns_the_positions() -> None:
    m = drives.DRIVES["mecanum"]
    assert tuple(m.positions) == ("LF", "LM", "LH", "RF", "RM", "RH")
    assert m.required == ("LF", "LH", "RF", "RH") and m.optional == ("LM", "RM")
    fragment = m.joints_schema()
    assert fragment["required"] == ["LF", "LH", "RF", "RH"]
    assert fragment["propertyNames"] == {"enum": ["LF", "LM", "LH", "RF", "RM", "RH"]}
    # the X pattern at the corners, the front pair's diagonal in the middle
    assert [m.diagonal(*m.positions[p]) for p in m.positions] == [1, 1, -1, -1, -1, 1]


def test_the_middle_rows_are_the_no_slip_physics() -> None:
    """rate = s / r (vx - rho k vy - sy ly wz) at (0, sy ly), checked symbolically for every
    position (the identity now includes the middle) and numerically here."""
    assert symbolic_identity("mecanum").ok
    kind = kinematics("mecanum")
    r, ly, k = 0.05, 0.22, 1.0  # k = -cot(135 deg)
    for position in ("LM", "RM"):
        sx, sy = kind.model.positions[position]
        rho = kind.rho(sx, sy)
        roller = (1.0, -rho * k)  # the contact roller's ground axis of that diagonal
        twist = (0.3, -0.7, 1.1)
        physics = no_slip_rate(0.0, sy * ly, r, (1.0, 0.0), roller, twist)
        assert physics == pytest.approx((twist[0] - rho * k * twist[1] - sy * ly * twist[2]) / r,
                                        abs=1e-12)


def test_the_hexacar_rows_fk_and_proofs(hexacar: Kinematics) -> None:
    assert [r.position for r in hexacar.rows] == ["LF", "LM", "LH", "RF", "RM", "RH"]
    assert all(c.ok for c in hexacar.checks), [c.name for c in hexacar.checks if not c.ok]
    ik, fk = np.array(hexacar.ik), np.array(hexacar.fk)
    # r = 0.05, lx = 0.35, ly = 0.22, k = 1; right wheels spin about -y (sign -1)
    corner, middle = 0.22 + 0.35, 0.22
    expected = [[20, -20, -corner / 0.05], [20, -20, -middle / 0.05], [20, 20, -corner / 0.05],
                [-20, -20, -corner / 0.05], [-20, -20, -middle / 0.05], [-20, 20, -corner / 0.05]]
    assert ik == pytest.approx(np.array(expected), abs=1e-12)
    assert np.max(np.abs(fk @ ik - np.eye(3))) < 1e-12
    assert conditioning(ik, (0, 1, 2)) > 0.9


def test_six_rows_span_the_twist_and_rollers_along_the_rolling_direction_lose_vy() -> None:
    """The six rows span (vx, vy, wz) (the middle pair's yaw arm is ly only); with k = 0
    (rollers at 90 deg) no row sees vy: the conditioning is 0."""
    kind = kinematics("mecanum")
    rows = []
    for position in kind.model.positions:
        sx, sy = kind.model.positions[position]
        rows.append([1.0, -kind.rho(sx, sy) * 1.0, -sy * (0.22 + (0.35 if sx else 0.0))])
    assert conditioning(np.array(rows), (0, 1, 2)) > 0.9
    flat = np.array([[1.0, 0.0, row[2]] for row in rows])
    assert conditioning(flat, (0, 1, 2)) == 0.0


def _hexacar_with(tmp_path: Path, old: str, new: str) -> list[str]:
    robot = tmp_path / "hexacar"
    shutil.copytree(ROOT / "robots" / "hexacar", robot)
    xacro = robot / "urdf" / "hexacar.urdf.xacro"
    text = xacro.read_text(encoding="utf-8")
    assert text.count(old) == 1
    xacro.write_text(text.replace(old, new), encoding="utf-8")
    result = describe(robot)
    return [f"{d.path}: {d.message}" for d in result.diagnostics if d.is_error]


LM = '<xacro:mecanum_wheel prefix="LM" x_reflect="0"  y_reflect="1"  axis_sign="1"  s="1"/>'


def test_a_middle_wheel_off_the_y_axis_is_an_error_at_its_joint(tmp_path: Path) -> None:
    # x_reflect 0.02 puts LM at x = 0.02 * 0.35 = 7 mm: its yaw arm ly + k x = 0.227 m, the
    # IK uses ly = 0.22 m (0.22 / 0.227 - 1 = -3.1 %)
    errors = _hexacar_with(tmp_path, LM, LM.replace('x_reflect="0" ', 'x_reflect="0.02" '))
    assert errors == [
        "wheels.joints.LM: middle wheels touch the ground at |x| = 0.007 m; the IK puts them at "
        "x = 0: LM_WHEEL_JNT is 7.0 mm off, 3.1 % in the yaw column; beyond "
        "wheels.geometry_tolerance (1.0 mm): a middle pair (LM, RM) must touch the ground at "
        "x = 0 of base_link, between the corners: check the URDF or wheels.nominal_posture"]


def test_a_middle_wheel_with_the_hind_pair_rollers_is_mirrored(tmp_path: Path) -> None:
    errors = _hexacar_with(tmp_path, LM, LM.replace('s="1"', 's="-1"'))
    assert len(errors) == 1 and errors[0].startswith("wheels.joints.LM: rollers at 45.000")
    assert "LM_WHEEL_JNT is 90.0\u00b0 off" in errors[0] and "a middle pair LM like LF" in errors[0]
