"""Roller wheels anywhere (generator/model/drives.py Rollers, generator/kinematics/drives.py
RollerWheelKinematics, the class omni shares) on robots/octocar: eight mecanum wheels off a
rectangle, two wheel sizes; each row is (c . v_contact) / (r (c . d)) from the URDF."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from examples import ROOT
from exports import OmniExport, mecanum_export, omni_export

from generator.kinematics.derive import Kinematics, conditioning, symbolic_identity
from generator.kinematics.drives import MecanumKinematics, Parameters, WheelRow, kinematics
from generator.kinematics.wheel_physics import no_slip_rate
from generator.model import drives
from generator.pipeline import describe

S = 0.5 ** 0.5
# robots/octocar/urdf/octocar.urdf.xacro written out: name -> (x, y, rolling radius, roller
# tilt sign s, spin axis sign along y). A positive rate drives a left wheel (+y axis) along
# +x, a right wheel (-y) along -x; the contact roller of tilt s lies along (1, -s).
OCTOCAR = {
    "L1": (0.45, 0.22, 0.05, 1, 1), "L2": (0.15, 0.27, 0.065, 1, 1),
    "L3": (-0.15, 0.27, 0.065, -1, 1), "L4": (-0.45, 0.22, 0.05, -1, 1),
    "R1": (0.45, -0.22, 0.05, -1, -1), "R2": (0.15, -0.27, 0.065, -1, -1),
    "R3": (-0.15, -0.27, 0.065, 1, -1), "R4": (-0.45, -0.22, 0.05, 1, -1),
}


def octocar_row(name: str) -> list[float]:
    """d rate / d (vx, vy, wz) of the no-slip condition c . (v_contact - r rate d) = 0."""
    x, y, r, s, axis = OCTOCAR[name]
    d, c = (float(axis), 0.0), (S, -s * S)
    along = c[0] * d[0] + c[1] * d[1]
    return [c[0] / (r * along), c[1] / (r * along), (c[1] * x - c[0] * y) / (r * along)]


@pytest.fixture(scope="module")
def octocar() -> Kinematics:
    described = describe(ROOT / "robots" / "octocar")
    assert described.ok and described.kinematics is not None, [
        str(d) for d in described.diagnostics]
    return described.kinematics


def test_omni_and_rollers_are_one_roller_wheel_class() -> None:
    omni, rollers = kinematics("omni"), kinematics("rollers")
    assert type(omni).__mro__[1] is type(rollers).__mro__[1]  # RollerWheelKinematics
    assert type(omni).rate is type(rollers).rate
    model = drives.DRIVES["rollers"]
    assert model.named and model.own_radii and model.rollers and model.min_wheels == 3
    assert model.keys == ("roller_axes",) and not drives.DRIVES["omni"].rollers
    # the omni row is the rollers row with the roller along the rolling direction
    twist = (0.3, -0.4, 0.9)
    row = WheelRow("W", "w", 1, 0, 0, 0, (0.2, -0.1), (0.6, 0.8), 1.25)
    params = Parameters(0.05, None, None, None, None)
    g = rollers.symbols({"wheel_rad": params.radius})
    as_omni = omni.rate(row, g, twist)
    as_rollers = rollers.rate(WheelRow(**{**row.__dict__, "roller": (0.6, 0.8)}), g, twist)
    assert as_rollers == pytest.approx(as_omni, abs=1e-12)


def test_the_rows_are_the_no_slip_physics() -> None:
    """Symbolically for the ideal corners (the X pattern's rollers, k symbolic) and here at
    an arbitrary wheel: the row against wheel_physics.no_slip_rate."""
    assert symbolic_identity("rollers").ok
    kind = kinematics("rollers")
    row = WheelRow("W", "w", 1, 0, 0, 0, (0.31, -0.17), (0.28, 0.96), 1.1, (0.8, -0.6))
    twist = (0.7, -0.2, 1.3)
    rate = kind.rate(row, kind.symbols({"wheel_rad": 0.04}), twist)
    assert rate == pytest.approx(no_slip_rate(0.31, -0.17, 0.04 * 1.1, (0.28, 0.96),
                                              (0.8, -0.6), twist), abs=1e-12)


def test_the_octocar_rows_are_its_urdf(octocar: Kinematics) -> None:
    assert [r.position for r in octocar.rows] == list(OCTOCAR)
    expected = np.array([octocar_row(n) for n in OCTOCAR])
    # exact() rounds contacts and rollers to 1e-12; over r >= 0.05 the rows to 1e-9
    assert np.max(np.abs(np.array(octocar.ik) - expected)) < 1e-9
    # each wheel keeps its radius: the mean 0.0575, the ratios 0.05 / 0.0575, 0.065 / 0.0575
    assert octocar.params is not None
    assert octocar.params.radius == pytest.approx(0.0575, abs=1e-12)
    assert [r.scale for r in octocar.rows] == pytest.approx(
        [OCTOCAR[n][2] / 0.0575 for n in OCTOCAR], abs=1e-12)


def test_on_a_rectangle_the_rows_are_the_mecanum_closed_form(octocar: Kinematics) -> None:
    """The outer wheels (1, 4) sit on the rectangle lx = 0.45, ly = 0.22 with r = 0.05: their
    rows are mecanum's s / r (vx - rho k vy - sy (ly + k lx) wz) at 135 deg."""
    mecanum = MecanumKinematics()
    g = mecanum.symbols({"wheel_rad": 0.05, "driveshaft_x": 0.45, "driveshaft_y": 0.22,
                         "mecanum_angle": 135.0})
    corner = {"L1": (1, 1), "L4": (-1, 1), "R1": (1, -1), "R4": (-1, -1)}
    ik = dict(zip(OCTOCAR, np.array(octocar.ik), strict=True))
    for name, (sx, sy) in corner.items():
        row = WheelRow(name, name, OCTOCAR[name][4], sx, sy, mecanum.rho(sx, sy))
        closed = [float(mecanum.rate(row, g, unit)) for unit in np.eye(3)]
        assert ik[name] == pytest.approx(closed, abs=1e-9)


def test_the_octocar_is_proved_and_spans_the_twist(octocar: Kinematics) -> None:
    assert {c.name: c.ok for c in octocar.checks} == dict.fromkeys(
        ["closed_form_symbolic_identity", "closed_form_equals_physical",
         "closed_form_equals_physical_20_twists", "pinocchio_no_slip_physics",
         "pinocchio_no_slip", "fk_times_ik_is_identity", "fk_is_least_squares_pseudo_inverse",
         "round_trip_twist_rates_twist"], True)
    ik, fk = np.array(octocar.ik), np.array(octocar.fk)
    assert np.max(np.abs(fk @ ik - np.eye(3))) < 1e-12
    # symmetric about both axes with the X pattern twice: the columns are orthogonal
    assert conditioning(ik, (0, 1, 2)) == pytest.approx(1.0, abs=1e-12)
    slip = {c.name: c for c in octocar.checks}["pinocchio_no_slip"]
    assert slip.max_abs_error < 1e-9  # m/s: the rows are the URDF's own geometry


def _octocar_with(tmp_path: Path, yaml_edit: tuple[str, str] = ("", ""),
                  xacro_edit: tuple[str, str] = ("", "")) -> list[str]:
    robot = tmp_path / "octocar"
    shutil.copytree(ROOT / "robots" / "octocar", robot)
    for path, (old, new) in ((robot / "robot.yaml", yaml_edit),
                             (robot / "urdf" / "octocar.urdf.xacro", xacro_edit)):
        text = path.read_text(encoding="utf-8")
        assert old in text
        path.write_text(text.replace(old, new), encoding="utf-8")
    described = describe(robot)
    return [f"{d.path}: {d.message}" for d in described.diagnostics if d.is_error]


def test_a_layout_that_loses_a_direction_is_refused_naming_it(tmp_path: Path) -> None:
    """Every wheel with the front-left roller pattern (tilt +1): the vx and vy columns are
    opposite, so the twist vx + vy moves no wheel."""
    text = (ROOT / "robots" / "octocar" / "urdf" / "octocar.urdf.xacro").read_text()
    same = text
    for name in ("L3", "L4", "R1", "R2"):
        same = same.replace(*_tilt(text, name, 1))
    robot = tmp_path / "octocar"
    shutil.copytree(ROOT / "robots" / "octocar", robot)
    (robot / "urdf" / "octocar.urdf.xacro").write_text(same, encoding="utf-8")
    errors = [f"{d.path}: {d.message}" for d in describe(robot).diagnostics if d.is_error]
    assert len(errors) == 1, errors
    head, rest = errors[0].split(" (conditioning ")
    assert head == "wheels.joints: the wheels cannot produce or observe the twist 1 vx + 1 vy"
    assert float(rest.split()[0]) < 1e-12, rest  # 0 but for float noise


def _tilt(text: str, name: str, s: int) -> tuple[str, str]:
    """(the wheel's macro line, the same with roller tilt sign s)."""
    line = next(x for x in text.splitlines() if f'prefix="{name}"' in x)
    old = next(p for p in line.split() if p.startswith("s="))
    return line, line.replace(f" {old} ", f" s=\"{s}\" ")


def test_a_declared_axis_is_judged_against_the_modelled_rollers(tmp_path: Path) -> None:
    errors = _octocar_with(tmp_path, ("  twist_limits:",
                                      "  roller_axes: {L1: 45}\n  twist_limits:"))
    assert errors == ["wheels.roller_axes.L1: 45 deg is 90 deg from the axis of the contact "
                      "roller modelled in the URDF (135 deg; angle_tolerance 0.5 deg); leave it "
                      "out or correct it"]
    assert _octocar_with(tmp_path / "b", ("  twist_limits:",
                                          "  roller_axes: {L1: -45.2}\n  twist_limits:")) == []


NO_ROLLERS = ('<xacro:mecanum_rollers prefix="${prefix}" i="0" s="${s}" rc="${rc}" rr="${rr}"/>',
              "")


def test_without_modelled_rollers_each_axis_is_declared(tmp_path: Path) -> None:
    errors = _octocar_with(tmp_path, xacro_edit=NO_ROLLERS)
    assert errors == [f"wheels.joints.{n}: the URDF models no rollers on {n}_WHEEL_JNT; declare "
                      f"the axis of its contact roller as wheels.roller_axes.{n} [deg from +x, "
                      "anticlockwise]" for n in OCTOCAR]


def test_declared_axes_give_the_rows_of_the_modelled_rollers(tmp_path: Path) -> None:
    """The rollers removed from the URDF and their axes declared (tilt +1: 135 deg, -1: 45
    deg): the rows are the modelled ones over the hub discs' radius 0.03 (the URDF's only
    wheel shape left), one radius for all, so every ratio is 1."""
    axes = ", ".join(f"{n}: {135 if OCTOCAR[n][3] > 0 else 45}" for n in OCTOCAR)
    robot = tmp_path / "octocar"
    assert _octocar_with(tmp_path, ("  twist_limits:", f"  roller_axes: {{{axes}}}\n"
                                    "  twist_limits:"), NO_ROLLERS) == []
    kin = describe(robot).kinematics
    assert kin is not None and kin.params is not None and kin.params.radius == 0.03
    expected = np.array([octocar_row(n) for n in OCTOCAR]) * np.array(
        [[OCTOCAR[n][2] / 0.03] for n in OCTOCAR])
    assert np.max(np.abs(np.array(kin.ik) - expected)) < 1e-9
    assert all(c.ok for c in kin.checks), [c.name for c in kin.checks if not c.ok]


def _four_wheels_two_sizes(tmp_path: Path, drive: str) -> Path:
    """octocar's corner wheels only (L1, L4, R1, R4 as LF, LH, RF, RH), the hind pair enlarged
    to 0.065 m (its centres raised: one ground)."""
    robot = tmp_path / "four"
    shutil.copytree(ROOT / "robots" / "octocar", robot)
    xacro = robot / "urdf" / "octocar.urdf.xacro"
    text = xacro.read_text(encoding="utf-8")
    for name in ("L4", "R4"):
        line = next(x for x in text.splitlines() if f'prefix="{name}"' in x)
        text = text.replace(line, line.replace('rc="0.038" rr="0.012"', 'rc="0.049" rr="0.016"'))
    xacro.write_text(text, encoding="utf-8")
    (robot / "robot.yaml").write_text(f"""schema_version: 1
name: four
urdf: {{file: urdf/octocar.urdf.xacro}}
hardware: {{profile: gazebo}}
wheels:
  drive: {drive}
  joints: {{LF: L1_WHEEL_JNT, LH: L4_WHEEL_JNT, RF: R1_WHEEL_JNT, RH: R4_WHEEL_JNT}}
  twist_limits: {{x: 1.0, y: 0.8, z: 1.2}}
""", encoding="utf-8")
    return robot


def test_mecanum_wheels_of_two_sizes_keep_each_radius_as_rollers(tmp_path: Path) -> None:
    """mecanum's closed form has one radius (mecanum_drive_controller's wheel_rad): a hind pair
    13 % larger is refused there with the pointer to rollers, whose rows keep each radius."""
    errors = [d.message for d in describe(_four_wheels_two_sizes(tmp_path, "mecanum"))
              .diagnostics if d.is_error]
    assert len(errors) == 1 and errors[0].startswith("wheel radius 0.05..0.065 m in the URDF; "
                                                     "the IK uses 0.0575 m"), errors
    assert errors[0].endswith("or use drive: rollers, whose rows keep each wheel's radius")
    described = describe(_four_wheels_two_sizes(tmp_path / "r", "rollers"))
    assert described.ok and described.kinematics is not None
    kin = described.kinematics
    radius = {"L1": 0.05, "L4": 0.065, "R1": 0.05, "R4": 0.065}
    expected = np.array([octocar_row(n) for n in radius]) * np.array(
        [[OCTOCAR[n][2] / radius[n]] for n in radius])
    assert np.max(np.abs(np.array(kin.ik) - expected)) < 1e-9
    assert all(c.ok for c in kin.checks), [c.name for c in kin.checks if not c.ok]
    # larger hind wheels couple vx and wz (their rows are smaller): 0.934, still far from 0.01
    assert conditioning(np.array(kin.ik), (0, 1, 2)) == pytest.approx(
        conditioning(expected, (0, 1, 2)), abs=1e-9)
    assert round(conditioning(expected, (0, 1, 2)), 3) == 0.934


def test_roller_wheels_of_three_sizes_on_legs_are_proved(tmp_path: Path) -> None:
    """kinematics: posture with roller wheels (declared axes 45 deg from each rolling
    direction) of 0.04, 0.05 and 0.06 m on legs: J(q) keeps each wheel's radius and roller,
    equals the URDF physics at the nominal posture and Pinocchio's no-slip everywhere."""
    export = OmniExport(legs=True, hub_radii=(0.04, 0.05, 0.06))
    description = omni_export(tmp_path, export)
    axes = ", ".join(f"W{i + 1}: {math.degrees(export.joint(i)[2]) + 45.0:.6f}"
                     for i in range(3))
    text = description.read_text(encoding="utf-8").replace("drive: omni", "drive: rollers")
    description.write_text(text.replace("  kinematics: posture", f"  roller_axes: {{{axes}}}\n"
                                        "  kinematics: posture"), encoding="utf-8")
    described = describe(tmp_path)
    assert described.ok, [d.format() for d in described.diagnostics if d.is_error]
    kin = described.kinematics
    assert kin is not None and kin.posture is not None
    assert [f.scale for f in kin.posture.frames] == pytest.approx([0.8, 1.0, 1.2], abs=1e-12)
    checks = {c.name: c for c in kin.checks}
    assert all(c.ok for c in checks.values()), [c.name for c in checks.values() if not c.ok]
    for name in ("posture_nominal_equals_urdf_physics", "posture_no_slip_pinocchio",
                 "posture_contacts_equal_pinocchio", "posture_fk_times_ik_is_identity"):
        assert checks[name].max_abs_error < 1e-9, name


def test_a_rounded_cad_mecanum_export_as_rollers_keeps_its_roller_angle(tmp_path: Path) -> None:
    """tests/exports.py's CAD-like mecanum export (rollers tilted by the rounded 0.785 rad,
    roller origins rounded to 5 decimals, hub and roller meshes) as roller wheels: each row
    uses the modelled roller itself, (cos 0.785, -+sin 0.785), not a snapped 45 deg, so the IK
    is the URDF's physics and Pinocchio's no-slip holds to rounding, no warning."""
    description = mecanum_export(tmp_path)
    description.write_text(description.read_text(encoding="utf-8").replace(
        "drive: mecanum", "drive: rollers"), encoding="utf-8")
    described = describe(tmp_path)
    assert described.ok, [d.format() for d in described.diagnostics if d.is_error]
    assert not [d for d in described.diagnostics if d.severity.name == "WARNING"]
    kin = described.kinematics
    assert kin is not None
    tilt = {"LF": 1, "LH": -1, "RF": -1, "RH": 1}  # mecanum_export's X pattern
    for row in kin.rows:
        assert row.roller == pytest.approx((math.cos(0.785), -tilt[row.position] *
                                            math.sin(0.785)), abs=1e-9)
    checks = {c.name: c for c in kin.checks}
    assert all(c.ok for c in checks.values())
    assert checks["pinocchio_no_slip"].max_abs_error < 1e-12 < checks["pinocchio_no_slip"].tolerance
    assert checks["closed_form_equals_physical"].max_abs_error < 1e-12
