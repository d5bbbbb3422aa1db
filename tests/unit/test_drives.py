"""The drive registry (generator/model/drives.py, generator/kinematics/drives.py): the schema
is the registry's, no other module compares a drive's name, and the fixed-geometry IK/FK
function works for any number of wheels (in CasADi and compiled)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from generator.kinematics import casadi_code
from generator.kinematics import drives as kinematics_drives
from generator.kinematics.drives import (
    KINEMATICS,
    Parameters,
    WheelRow,
    evaluate,
    fixed_function,
    kinematics,
)
from generator.model import drives
from generator.source import schema

REPO = Path(__file__).resolve().parents[2]
REGISTRY = {REPO / "generator/model/drives.py", REPO / "generator/kinematics/drives.py"}
FLAGS = ["-std=c++17", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wconversion"]
MECANUM = Parameters(0.05, 0.235, 0.188, 135.0, None)
SKID = Parameters(0.1, None, None, None, 0.5)


def _row(drive: str, position: str, sign: int) -> WheelRow:
    kind = kinematics(drive)
    sx, sy = kind.model.positions[position]
    return WheelRow(position, f"{position}_{sign}", sign, sx, sy, kind.rho(sx, sy))


# 6-wheel skid-steer, three wheels a side, mixed axis signs
SKID_6 = tuple(_row("differential", p, s) for p, s in (
    ("LEFT", 1), ("LEFT", -1), ("LEFT", 1), ("RIGHT", -1), ("RIGHT", 1), ("RIGHT", -1)))
# mecanum-type rows: three wheels (J square) and six (two at the front corners, two hind right)
MECANUM_3 = tuple(_row("mecanum", p, 1) for p in ("LF", "LH", "RF"))
MECANUM_6 = tuple(_row("mecanum", p, s) for p, s in (
    ("LF", 1), ("LF", -1), ("LH", 1), ("RF", -1), ("RH", 1), ("RH", -1)))
# a six-wheel base: the corners and the middle pair LM, RM (right wheels about -y)
MECANUM_MIDDLE = tuple(_row("mecanum", p, 1 if p[0] == "L" else -1)
                       for p in ("LF", "LM", "LH", "RF", "RM", "RH"))
CASES = [("differential", SKID_6, SKID), ("mecanum", MECANUM_3, MECANUM),
         ("mecanum", MECANUM_6, MECANUM), ("mecanum", MECANUM_MIDDLE, MECANUM)]


def test_the_schema_is_the_registrys() -> None:
    wheels = schema.schema()["properties"]["wheels"]
    assert wheels["properties"]["drive"]["enum"] == list(drives.NAMES)
    assert wheels["properties"]["joints"]["propertyNames"] == {"pattern": drives.WHEEL_NAME}
    assert wheels["allOf"] == drives.schema_fragments()


def test_every_drive_has_kinematics_and_runtime_parameters_radius_first() -> None:
    assert set(KINEMATICS) == set(drives.DRIVES)
    for name, kind in KINEMATICS.items():
        assert kind.model is drives.DRIVES[name]
        assert kind.runtime[0].member == "wheel_rad"


def test_no_module_outside_the_registry_compares_a_drive_name() -> None:
    names = "|".join(re.escape(n) for n in drives.DRIVES)
    literal = re.compile(rf"""["']({names})["']""")
    offenders = [f"{p.relative_to(REPO)}:{i}" for p in sorted((REPO / "generator").rglob("*.py"))
                 if p not in REGISTRY
                 for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
                 if literal.search(line)]
    assert offenders == []
    templates = [p.relative_to(REPO) for p in (REPO / "templates").rglob("*.j2")
                 if re.search(rf"v\.({names})\b|==\s*[\"']({names})", p.read_text("utf-8"))]
    assert templates == []


@pytest.mark.parametrize(("drive", "rows", "params"), CASES)
def test_the_fixed_function_is_the_least_squares_inverse_for_any_number_of_wheels(
        drive: str, rows: tuple[WheelRow, ...], params: Parameters) -> None:
    ik, fk = evaluate(kinematics(drive), rows, params)
    assert ik.shape == (len(rows), 3) and fk.shape == (3, len(rows))
    columns = list(drives.DRIVES[drive].columns)
    pinv = np.zeros_like(fk)
    pinv[columns] = np.linalg.pinv(ik[:, columns])
    assert np.max(np.abs(fk - pinv)) < 1e-12
    target = np.diag([1.0 if c in columns else 0.0 for c in range(3)])
    assert np.max(np.abs(fk @ ik - target)) < 1e-12


def test_six_wheel_skid_steer_rows_and_per_side_average() -> None:
    ik, fk = evaluate(kinematics("differential"), SKID_6, SKID)
    # rate = s / r (vx - sy t / 2 wz): r = 0.1, t = 0.5
    assert ik @ np.array([1.0, 0.0, 2.0]) == pytest.approx([5, -5, 5, -15, 15, -15], abs=1e-12)
    # the odometry averages each side: r / (2 n_side) and r / (t n_side)
    assert fk[0] == pytest.approx([s.sign * 0.1 / 6 for s in SKID_6], abs=1e-15)
    assert fk[2] == pytest.approx([-s.sign * s.sy * 0.1 / 1.5 for s in SKID_6], abs=1e-15)
    assert np.all(fk[1] == 0.0)


def test_the_four_wheel_mecanum_function_equals_the_textbook_closed_form() -> None:
    rows = tuple(_row("mecanum", p, 1) for p in ("LF", "LH", "RF", "RH"))
    ik, fk = evaluate(kinematics("mecanum"), rows, MECANUM)
    k, arm, r = MECANUM.kappa, MECANUM.yaw_arm, MECANUM.radius
    for i, w in enumerate(rows):
        assert ik[i] == pytest.approx([1 / r, -w.rho * k / r, -w.sy * arm / r], abs=1e-12)
        assert fk[:, i] == pytest.approx([r / 4, -w.rho * r / (4 * k), -w.sy * r / (4 * arm)],
                                         abs=1e-15)


@pytest.mark.cpp
@pytest.mark.parametrize(("drive", "rows", "params"), CASES)
def test_the_compiled_fixed_function_equals_casadi(
        drive: str, rows: tuple[WheelRow, ...], params: Parameters, tmp_path: Path) -> None:
    compiler = shutil.which("g++")
    if compiler is None:
        pytest.skip("g++ is not installed")
    kind = kinematics(drive)
    e = casadi_code.emit(fixed_function(kind, rows))
    values = [float(getattr(params, p.field)) for p in kind.runtime]
    n = len(rows)
    source = "\n".join([
        "#include <cmath>", "#include <cstdio>", "namespace gen {", *e.helpers,
        "inline void fixed(const double * const * arg, double * const * res) noexcept {",
        e.body, "}", "}  // namespace gen",
        "int main() {",
        f"  const double p[{len(values)}] = {{{', '.join(repr(v) for v in values)}}};",
        f"  double ik[{3 * n}]; double fk[{3 * n}]; const double * arg[1] = {{p}};",
        "  double * res[2] = {ik, fk}; gen::fixed(arg, res);",
        '  for (double v : ik) std::printf("%.17g ", v);',
        '  for (double v : fk) std::printf("%.17g ", v);', "  return 0;", "}"])
    (tmp_path / "fixed.cpp").write_text(source, encoding="utf-8")
    build = subprocess.run([compiler, *FLAGS, "fixed.cpp", "-o", "fixed"], cwd=tmp_path,
                           capture_output=True, text=True, check=False)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(tmp_path / "fixed")], capture_output=True, text=True, check=True)
    got = np.array([float(v) for v in run.stdout.split()])
    ik, fk = evaluate(kind, rows, params)
    want = np.concatenate([ik.ravel(order="F"), fk.ravel(order="F")])
    assert np.max(np.abs(got - want) / np.maximum(1.0, np.abs(want))) < 1e-14


def _roller_rows(dy: float = 0.22) -> tuple[WheelRow, ...]:
    """Three named wheels with their own contact, rolling direction, radius and roller."""
    return (WheelRow("L1", "l1", 1, 0, 0, 0, (0.45, dy), (1.0, 0.0), 0.87, (0.7071, -0.7071)),
            WheelRow("R1", "r1", 1, 0, 0, 0, (0.45, -dy), (1.0, 0.0), 1.13, (0.7071, 0.7071)),
            WheelRow("B", "b", -1, 0, 0, 0, (-0.4, 0.0), (0.0, 1.0), 1.0, (0.6, 0.8)))


ROLLERS = Parameters(0.05, None, None, None, None)


def test_the_fixed_function_is_kept_per_drive_and_rows_and_a_hit_equals_a_miss() -> None:
    kinematics_drives._fixed.clear()
    kind = kinematics("rollers")
    miss = fixed_function(kind, _roller_rows())
    hit = fixed_function(kind, _roller_rows())  # equal rows, other objects
    assert hit is miss
    built = kinematics_drives._build_fixed_function(kind, _roller_rows())
    values = [0.05]
    assert [np.array(x).tolist() for x in hit(values)] == \
        [np.array(x).tolist() for x in built(values)]
    assert casadi_code.emit(hit) == casadi_code.emit(built)  # the controller's code as well
    # another drive with rows of the same text is another function
    assert fixed_function(kinematics("omni"), _roller_rows()) is not miss


def test_a_changed_number_in_the_rows_is_another_fixed_function() -> None:
    kinematics_drives._fixed.clear()
    kind = kinematics("rollers")
    ik, _ = evaluate(kind, _roller_rows(), ROLLERS)
    moved, _ = evaluate(kind, _roller_rows(0.22 + 1e-15), ROLLERS)
    assert fixed_function(kind, _roller_rows(0.22 + 1e-15)) is not fixed_function(
        kind, _roller_rows())
    assert moved[0, 2] != ik[0, 2]  # the yaw column sees the contact's y
    # -0.0 and 0.0 are equal floats but not the same row (a sign of zero can be printed)
    zero = (WheelRow("L", "l", 1, 0, 1, 0, (0.0, 0.3), (1.0, 0.0)),
            WheelRow("R", "r", 1, 0, -1, 0, (0.0, -0.3), (1.0, 0.0)))
    negative = (WheelRow("L", "l", 1, 0, 1, 0, (-0.0, 0.3), (1.0, 0.0)), zero[1])
    omni = kinematics("omni")
    assert fixed_function(omni, zero) is not fixed_function(omni, negative)


def test_rows_holding_symbols_are_not_kept_and_the_kept_functions_are_bounded() -> None:
    import casadi as ca

    kinematics_drives._fixed.clear()
    kind = kinematics("rollers")
    lx = ca.SX.sym("lx")
    symbolic = (WheelRow("L1", "l1", 1, 0, 0, 0, (lx, 0.2), (1.0, 0.0)),
                *_roller_rows()[1:])
    assert fixed_function(kind, symbolic) is not fixed_function(kind, symbolic)
    assert len(kinematics_drives._fixed) == 0
    made = [fixed_function(kind, _roller_rows(0.2 + i * 1e-3))
            for i in range(kinematics_drives.FIXED_FUNCTIONS + 5)]
    assert len(kinematics_drives._fixed) == kinematics_drives.FIXED_FUNCTIONS
    # the five least recently used were dropped (rebuilt when asked again), the others kept
    assert fixed_function(kind, _roller_rows(0.2 + 5 * 1e-3)) is made[5]
    assert fixed_function(kind, _roller_rows(0.2 + 4 * 1e-3)) is not made[4]
