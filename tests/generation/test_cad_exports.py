"""Every description `validate` accepts generates a package whose own tests pass — also when
the URDF deviates from the IK's ideal layout within the tolerances, as CAD exports do: roller
angles rounded in the rpy (134.977° for 135°), roller origins rounded to a few digits, the
radius measured on meshes, wheel axes tilted by a rounded yaw or a `-1.57` roll. In fixed
mode the controller evaluates the closed form; in posture mode it evaluates J(q) from the URDF
chains, which differs from the closed form by what the tolerances accept (the real Mulinex
quadrupeds' case): their generated GoogleTests must hold either way. An omni base's rows are
its URDF's own geometry, rounded numbers and meshes included: its IK is exactly the physics of
what the URDF says (no idealised layout to deviate from), and Pinocchio's no-slip residual at
the contacts stays far inside the tolerance model's bound."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from exports import MecanumExport, OmniExport, differential_export, mecanum_export, omni_export
from generation_support import compile_and_run_core_tests

from generator.base.diagnostics import Severity
from generator.pipeline import Described, describe

LEGS = ("LF", "LH", "RF", "RH")
POSTURE_YAML = """  kinematics: posture
joints: [LF_HFE, LH_HFE, RF_HFE, RH_HFE]
postures:
  crouch:
    duration: 2.0
    joints: {LF_HFE: 0.3, LH_HFE: -0.3, RF_HFE: 0.3, RH_HFE: -0.3}
"""


def _valid_with_deviations(robot_dir: Path) -> Described:
    """Described without errors, with at least one tolerance warning (the CAD-like case)."""
    result = describe(robot_dir)
    assert result.ok, [d.format() for d in result.diagnostics if d.is_error]
    warnings = [d.message for d in result.diagnostics if d.severity is Severity.WARNING]
    assert any("within wheels." in w for w in warnings), warnings
    return result


def _mecanum(root: Path, export: MecanumExport, posture: bool) -> Path:
    description = mecanum_export(root, export)
    if posture:
        description.write_text(description.read_text(encoding="utf-8") + POSTURE_YAML,
                               encoding="utf-8")
    return root


CASES = {
    "rounded_rollers_fixed": (MecanumExport(), False),
    "tilted_axes_fixed": (MecanumExport(wheel_rpy="0 0 0.003"), False),
    "rounded_rollers_posture": (MecanumExport(legs=True), True),
    "tilted_axes_posture": (MecanumExport(legs=True, wheel_rpy="0 0 0.003"), True),
}


@pytest.mark.cpp
@pytest.mark.parametrize("case", sorted(CASES))
def test_a_mecanum_cad_export_generates_a_package_whose_tests_pass(case: str,
                                                                    tmp_path: Path) -> None:
    export, posture = CASES[case]
    robot_dir = _mecanum(tmp_path / "robot", export, posture)
    result = _valid_with_deviations(robot_dir)
    kin = result.kinematics
    assert kin is not None
    gap = float(np.max(np.abs(np.asarray(kin.controller_ik) - np.asarray(kin.ik))))
    if posture:
        # The controller's J(q_nominal) is not the closed form: the generated tests must not
        # assume it is (they did, and failed on the real Mulinex by 2.3e-3 in 20).
        assert kin.posture is not None and gap > 1e-6
        assert np.all(np.abs(np.asarray(kin.controller_ik) - np.asarray(kin.ik))
                      <= np.asarray(kin.bound))
    else:
        assert gap == 0.0
    listed = compile_and_run_core_tests(robot_dir, "car", tmp_path)
    assert "IkMatrixMatchesCasadi" in listed
    if posture:
        assert "NominalPostureIsTheFixedClosedFormWithinTheTolerances" in listed


@pytest.mark.cpp
def test_a_vendor_differential_base_with_rounded_rpy_generates_passing_tests(
        tmp_path: Path) -> None:
    robot_dir = tmp_path / "robot"
    differential_export(robot_dir, rpy="-1.57 0 0")
    _valid_with_deviations(robot_dir)
    listed = compile_and_run_core_tests(robot_dir, "base", tmp_path)
    assert "WheelRatesToTwistVectors" in listed


OMNI_CASES = {
    "kiwi_hub_meshes": OmniExport(),
    "four_unequal_rollers": OmniExport(angles=(10.0, 140.0, 250.0, 300.0), rollers=8),
    # each wheel on a leg swinging it in and out (posture kinematics); the fixed rows are
    # those at the nominal posture (crouch: every leg at 0.3 rad), not at the rounded joints
    "legs_posture": OmniExport(legs=True),
    # the same legs with wheels of 0.04, 0.05 and 0.06 m: J(q) keeps each wheel's ratio to
    # wheel_rad, as the fixed rows do
    "legs_unequal_radii": OmniExport(legs=True, hub_radii=(0.04, 0.05, 0.06)),
}
# exact() (generator/kinematics/drives.py) rounds each contact coordinate and rolling
# component to 1e-12; a row entry sums at most four such terms (|p| <= 0.2 m) over r >= 0.04 m
ROUNDING = 4 * 1e-12 / 0.04


@pytest.mark.parametrize("case", sorted(OMNI_CASES))
def test_an_omni_cad_export_is_its_urdf_physics(case: str, tmp_path: Path) -> None:
    export = OMNI_CASES[case]
    omni_export(tmp_path, export)
    result = describe(tmp_path)
    assert result.ok, [d.format() for d in result.diagnostics if d.is_error]
    assert not [d for d in result.diagnostics if d.severity is Severity.WARNING]
    kin = result.kinematics
    assert kin is not None and kin.params is not None
    assert kin.params.radius == pytest.approx(export.radius, abs=1e-12)  # exact()'s rounding
    if not export.legs:
        expected = [export.row(i, export.radius) for i in range(len(export.angles))]
        assert np.max(np.abs(np.asarray(kin.ik) - np.asarray(expected))) < ROUNDING
    else:  # J(q) from the chains: at the nominal posture the fixed rows, within the bound
        assert kin.posture is not None
        assert np.all(np.abs(np.asarray(kin.controller_ik) - np.asarray(kin.ik))
                      <= np.asarray(kin.bound))
    checks = {c.name: c for c in kin.checks}
    assert all(c.ok for c in checks.values()), [c for c in checks.values() if not c.ok]
    no_slip = checks["pinocchio_no_slip"]
    assert no_slip.max_abs_error < 1e-9 < no_slip.tolerance  # far inside the bound
    fk = np.asarray(kin.fk)
    assert np.max(np.abs(fk @ np.asarray(kin.ik) - np.eye(3))) < 1e-12


@pytest.mark.cpp
@pytest.mark.parametrize("case", ["four_unequal_rollers", "legs_posture", "legs_unequal_radii"])
def test_an_omni_cad_export_generates_a_package_whose_tests_pass(case: str,
                                                                 tmp_path: Path) -> None:
    robot_dir = tmp_path / "robot"
    omni_export(robot_dir, OMNI_CASES[case])
    listed = compile_and_run_core_tests(robot_dir, "omni", tmp_path)
    assert "IkMatrixMatchesCasadi" in listed
    if OMNI_CASES[case].legs:
        assert "NominalPostureIsTheFixedClosedFormWithinTheTolerances" in listed


def test_a_differential_base_with_wheels_of_two_radii_keeps_each(tmp_path: Path) -> None:
    """Front wheels of 0.033 m, rear ones of 0.05 m (centres at their heights, one ground):
    each row over its own radius, wheel_rad their mean; no radius deviation is reported."""
    differential_export(tmp_path, rpy="-1.5707963267948966 0 0", rear_radius=0.05)
    result = describe(tmp_path)
    assert result.ok, [d.format() for d in result.diagnostics if d.is_error]
    assert not [d for d in result.diagnostics if d.severity is Severity.WARNING]
    kin = result.kinematics
    assert kin is not None and kin.params is not None
    assert kin.params.radius == pytest.approx(0.0415, abs=1e-12)
    half = 0.08  # the track is 0.16 m
    expected = [[1 / r, 0.0, -sy * half / r] for sy in (1, -1) for r in (0.033, 0.05)]
    # the ratios are rounded to 1e-12 (exact()): below 1e-10 in rates of at most 30 rad/s
    assert np.max(np.abs(np.asarray(kin.ik) - np.asarray(expected))) < 1e-9
    assert all(c.ok for c in kin.checks)


@pytest.mark.cpp
def test_a_differential_base_with_wheels_of_two_radii_generates_passing_tests(
        tmp_path: Path) -> None:
    robot_dir = tmp_path / "robot"
    differential_export(robot_dir, rpy="-1.5707963267948966 0 0", rear_radius=0.05)
    listed = compile_and_run_core_tests(robot_dir, "base", tmp_path)
    assert "IkMatrixMatchesCasadi" in listed
