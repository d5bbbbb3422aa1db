"""`mulinex-gen import-hardware`: an existing <ros2_control> tag of the pi3hat plugin becomes
the description's hardware section; what has no home is reported, the rest of the file is
kept as it was."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml

from generator.cli.main import main
from generator.pipeline import describe

REPO = Path(__file__).resolve().parents[2]

# A tag in the plugin README's format (its example joint HIP and distributor), written here.
README_TAG = """\
<?xml version="1.0"?>
<robot name="leg" xmlns:xacro="http://ros.org/wiki/xacro">
  <ros2_control name="MoteusPi3Hat_Interface" type="system">
    <hardware>
      <plugin>pi3hat_hw_interface/MoteusPi3Hat_Interface</plugin>
      <param name="timeout_ns">0</param>
      <param name="min_tx_wait_ns">20000</param>
      <param name="CPU_affinity">1</param>
      <param name="request_attitude">1</param>
      <param name="attitude_hz">400</param>
      <param name="main_timeout">1000000</param>
    </hardware>
    <joint name="LF_HFE">
      <param name="id">4</param>
      <param name="bus">1</param>
      <param name="second_encoder_source">-1</param>
      <param name="type">motor</param>
      <param name="KP">100.0</param>
      <param name="KD">1.0</param>
      <param name="max_pos_limit">0.0</param>
      <param name="min_pos_limit">-1.5</param>
      <param name="max_effort">15.0</param>
      <param name="actuator_trasmission">9.0</param>
      <param name="position_offset">-0.1059179</param>
      <param name="p_offset">0.2</param>
      <param name="position_res">64</param>
      <param name="velocity_res">64</param>
      <param name="torque_res">64</param>
      <param name="q_current_res">8</param>
      <param name="temperature_res">16</param>
      <param name="position_error_res">64</param>
    </joint>
    <joint name="LF_KFE">
      <param name="id">5</param>
      <param name="bus">1</param>
      <param name="second_encoder_source">1</param>
      <param name="type">motor</param>
      <param name="KP">100.0</param>
      <param name="KD">1.0</param>
      <param name="max_effort">15.0</param>
      <param name="actuator_trasmission">9.0</param>
      <param name="second_encoder_trasmission">3.23076923</param>
      <param name="second_encoder_position_res">64</param>
      <param name="second_encoder_velocity_res">32</param>
    </joint>
    <joint name="ARM_J1">
      <param name="id">9</param>
      <param name="bus">2</param>
      <param name="type">motor</param>
    </joint>
    <joint name="dist">
      <param name="id">32</param>
      <param name="bus">5</param>
      <param name="type">power_dist</param>
      <param name="voltage">64</param>
      <param name="current">64</param>
      <param name="temperature">32</param>
      <param name="lock_time">0</param>
    </joint>
  </ros2_control>
</robot>
"""

DESCRIPTION = """\
# yaml-language-server: $schema=../../schemas/robot.schema.json
# A leg on the bench.
schema_version: 1
name: quadruped
urdf:
  file: {urdf}
hardware:
  profile: mock  # until the motor table is known
  system_name: Bench
# the joints on the bench
joints: [LF_HFE, LF_KFE]
second_encoder_joints: [LF_KFE]
distributors: [dist]
"""


def _write(tmp_path: Path) -> tuple[Path, Path]:
    robot = tmp_path / "robots" / "quadruped"
    robot.mkdir(parents=True)
    urdf = REPO / "robots/quadruped/urdf/quadruped.urdf.xacro"
    (robot / "robot.yaml").write_text(DESCRIPTION.format(urdf=urdf), encoding="utf-8")
    tag = tmp_path / "leg.urdf.xacro"
    tag.write_text(README_TAG, encoding="utf-8")
    return robot, tag


def test_a_tag_becomes_the_hardware_section(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    robot, tag = _write(tmp_path)
    before = (robot / "robot.yaml").read_text(encoding="utf-8")
    code = main(["import-hardware", str(robot), "--from", str(tag), "-v"])
    out, err = capsys.readouterr()
    assert code == 0, err
    text = (robot / "robot.yaml").read_text(encoding="utf-8")
    # everything outside hardware: is kept as it was, comments included
    head, tail = before.split("hardware:")[0], before.split("# the joints on the bench")[1]
    assert text.startswith(head) and text.endswith("# the joints on the bench" + tail)
    hardware = yaml.safe_load(text)["hardware"]
    # LF_KFE leaves out its position offset, min_pos_limit and resolutions: the plugin's one
    # parser object keeps LF_HFE's, so they are imported as shared values
    assert hardware == {
        "profile": "pi3hat", "system_name": "Bench",
        "pi3hat": {"timeout_ns": 0, "min_tx_wait_ns": 20000, "CPU_affinity": 1,
                   "request_attitude": True, "attitude_hz": 400},
        "motor_defaults": {"transmission": 9.0, "kp": 100.0, "kd": 1.0,
                           "position_offset": -0.1059179,
                           "limits": {"min_position": -1.5, "max_effort": 15.0},
                           "resolutions": {"temperature": 16}},
        "motors": {"LF_HFE": {"id": 4, "bus": 1},
                   "LF_KFE": {"id": 5, "bus": 1,
                              "second_encoder": {"source": 1, "transmission": 3.23076923},
                              "resolutions": {"second_encoder_velocity": 32}}},
        "distributors": {"dist": {"id": 32, "resolutions": {"temperature": 32}}},
    }
    reported = [line for line in err.splitlines() if line.startswith("not imported: ")]
    assert reported == [
        "not imported: <hardware> param main_timeout: the plugin's old name of timeout_ns; "
        "today's plugin ignores it",
        "not imported: joint LF_HFE param p_offset: the plugin's old name of position_offset; "
        "today's plugin ignores it",
        "not imported: joint LF_HFE param position_error_res: mulinex-gen does not write it (the "
        "plugin never resets it to 0 for the motors after this one)",
        "not imported: joint ARM_J1: not a motor of the description (add it to joints or "
        "wheels.joints)",
        "not imported: distributor dist param lock_time: not written (the plugin parses it "
        "into the state field)",
    ]
    assert "note: joint LF_HFE: max_pos_limit 0 (no limit) left out: the URDF limit applies" \
        in out
    assert ("note: joint LF_KFE leaves out min_pos_limit, position_offset, position_res, "
            "q_current_res, temperature_res, torque_res, velocity_res: the plugin keeps the "
            "values of LF_HFE (imported as such)") in out
    assert out.endswith("ok: robots/quadruped (no wheels, 2 joints)\n") or \
        "(no wheels, 2 joints)" in out
    result = describe(robot)
    assert result.ok, [d.format() for d in result.diagnostics]


def test_a_tag_that_queries_too_little_is_reported_at_its_lines(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Imported faithfully: the controller's claims the tag did not query are errors at the
    imported values."""
    robot, tag = _write(tmp_path)
    tag.write_text(README_TAG.replace('<param name="velocity_res">64</param>', "")
                   .replace('<param name="q_current_res">8</param>',
                            '<param name="q_current_res">0</param>'), encoding="utf-8")
    assert main(["import-hardware", str(robot), "--from", str(tag)]) == 1
    errors = [d for d in describe(robot).diagnostics if d.is_error]
    assert sorted({d.path for d in errors}) == [
        "hardware.motor_defaults.resolutions.q_current",
        "hardware.motor_defaults.resolutions.velocity"]
    assert "the controller claims LF_HFE/velocity" in capsys.readouterr().err


def test_print_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    robot, tag = _write(tmp_path)
    before = (robot / "robot.yaml").read_bytes()
    assert main(["import-hardware", str(robot), "--from", str(tag), "--print"]) == 0
    out, _ = capsys.readouterr()
    assert out.startswith("hardware:\n  profile: \"pi3hat\"  # imported from leg.urdf.xacro "
                          "(<ros2_control name=\"MoteusPi3Hat_Interface\">)\n")
    assert (robot / "robot.yaml").read_bytes() == before


def test_no_tag_is_exit_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    robot, tag = _write(tmp_path)
    tag.write_text('<robot name="x"><link name="a"/></robot>', encoding="utf-8")
    assert main(["import-hardware", str(robot), "--from", str(tag)]) == 1
    assert "cannot import: no <ros2_control> tag in the file" in capsys.readouterr().err
    assert main(["import-hardware", str(robot), "--from", str(tmp_path / "none.urdf")]) == 2


def _hardware(path: Path) -> dict[str, Any]:
    result = describe(path)
    assert result.ok, [d.format() for d in result.diagnostics]
    assert result.robot is not None
    hardware: dict[str, Any] = result.robot.to_json()["hardware"]
    for motor in hardware["motors"]:
        motor.pop("given")  # where a value was written (defaults or own entry) may differ
    return hardware


@pytest.mark.parametrize("robot", ["omnicar", "omniquad", "quadruped"])
def test_the_generated_tag_imports_back_to_the_same_hardware(tmp_path: Path, robot: str) -> None:
    """Generated pi3hat tag -> import-hardware -> the same motor table, params and
    distributors (the description's factoring into motor_defaults may differ)."""
    copy = tmp_path / "robots" / robot
    shutil.copytree(REPO / "robots" / robot, copy)
    data = yaml.safe_load((copy / "robot.yaml").read_text(encoding="utf-8"))
    data["hardware"] = {"profile": "mock", "system_name": data["hardware"]["system_name"]} \
        if "system_name" in data["hardware"] else {"profile": "mock"}
    (copy / "robot.yaml").write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    package = REPO / "generated" / robot / f"{robot}_controller"
    wrapper = tmp_path / "robot.urdf.xacro"
    wrapper.write_text(
        '<?xml version="1.0"?>\n<robot name="w" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        f'  <xacro:include filename="{package}/urdf/{robot}.ros2_control.xacro"/>\n'
        f'  <xacro:{robot}_ros2_control/>\n</robot>\n', encoding="utf-8")
    assert main(["import-hardware", str(copy), "--from", str(wrapper), "-q"]) == 0
    assert _hardware(copy) == _hardware(REPO / "robots" / robot)
