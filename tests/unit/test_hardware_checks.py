"""generator.validate.hardware_checks: the rules of the plugin that reads the motor table apply
to the profile whose tag carries it (pi3hat) and to no other; every diagnostic points at a key the
file has, or at the section where the key it names is to be added. `kinematics` reports the
geometry of a description whose motor table is not filled in yet."""

from __future__ import annotations

from pathlib import Path

import pytest

from generator.base.diagnostics import Severity
from generator.cli.main import main
from generator.pipeline import describe

# A mobile manipulator's torso: a prismatic lift whose URDF lower limit is 0 (as TIAGo's
# torso_lift_joint), which the pi3hat plugin would read as "no limit".
URDF = """<?xml version="1.0"?>
<robot name="lift">
  <link name="base_link"/>
  <link name="torso"/>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/><child link="torso"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.35" effort="2000" velocity="0.07"/>
  </joint>
</robot>
"""
PLUGIN_WORDS = ("plugin", "pi3hat", "moteus")


def _robot(tmp_path: Path, hardware: str) -> Path:
    (tmp_path / "lift.urdf").write_text(URDF, encoding="utf-8")
    (tmp_path / "robot.yaml").write_text(
        "schema_version: 1\nname: lift\nurdf: {file: lift.urdf}\n"
        f"{hardware}joints: [torso_lift_joint]\n", encoding="utf-8")
    return tmp_path


def _located(result_path: Path) -> list[tuple[int, int, str, Severity, str]]:
    result = describe(result_path)
    return [(d.mark.line, d.mark.column, d.path, d.severity, d.message)
            for d in result.diagnostics if d.severity is not Severity.INFO]


@pytest.mark.parametrize("hardware", [
    "hardware:\n  profile: mock\n",
    "hardware:\n  profile: mock\n  motors:\n    torso_lift_joint: {id: 1, bus: 1, "
    "transmission: 0.0}\n",
    "hardware:\n  profile: gazebo\n",
    "hardware:\n  profile: custom\n  custom: {plugin: my_hw/LiftSystem}\n",
])
def test_no_plugin_rule_on_a_profile_without_the_motor_table(tmp_path: Path,
                                                             hardware: str) -> None:
    found = _located(_robot(tmp_path, hardware))
    assert [f for f in found if any(w in f[4] for w in PLUGIN_WORDS)] == []
    assert [f for f in found if f[3] is Severity.ERROR] == []


def test_the_zero_limit_warning_of_the_pi3hat_profile_is_at_the_motor_entry(
        tmp_path: Path) -> None:
    hardware = ("hardware:\n  profile: pi3hat\n  motors:\n    torso_lift_joint: {id: 1, bus: 1, "
                "transmission: 1.0, kp: 10.0, kd: 1.0}\n")
    found = _located(_robot(tmp_path, hardware))
    assert found == [(7, 5, "hardware.motors.torso_lift_joint", Severity.WARNING,
                      "min_position of joint torso_lift_joint is 0, which the plugin treats as "
                      "no limit (moteus nan); set hardware.motors.torso_lift_joint.limits."
                      "min_position just inside it (e.g. 0.001) to keep the limit")]


def test_a_missing_motor_table_is_reported_at_the_section_that_exists(tmp_path: Path) -> None:
    found = _located(_robot(tmp_path, "hardware:\n  system_name: Lift\n"))
    errors = [f for f in found if f[3] is Severity.ERROR]
    assert [f[:3] for f in errors] == [(4, 1, "hardware")] * 2
    assert errors[1][4] == ("every motor needs transmission, kp, kd for the pi3hat profile; "
                            "set them in hardware.motor_defaults (or per motor)")
    assert errors[0][4].startswith("the pi3hat profile needs the id and bus of every motor; add "
                                   "hardware.motors.<joint>: {id: ..., bus: ...} for "
                                   "torso_lift_joint")


def test_kinematics_reports_the_geometry_before_the_motor_table_is_filled(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    root = Path(__file__).resolve().parents[2]
    (tmp_path / "robot.yaml").write_text(
        (root / "robots" / "omnicar" / "robot.yaml").read_text(encoding="utf-8")
        .replace("file: urdf/", f"file: {root}/robots/omnicar/urdf/"), encoding="utf-8")
    text = (tmp_path / "robot.yaml").read_text(encoding="utf-8")
    start, end = text.index("hardware:"), text.index("wheels:")
    (tmp_path / "robot.yaml").write_text(text[:start] + text[end:], encoding="utf-8")
    assert main(["validate", str(tmp_path)]) == 1
    capsys.readouterr()
    assert main(["kinematics", str(tmp_path)]) == 0
    out, err = capsys.readouterr()
    assert "the pi3hat profile needs the id and bus of every motor" in err
    assert "IK  wheel rate [rad/s] = J (vx, vy, wz):" in out
    assert "error(s) of the hardware section above do not affect the kinematics" in out
