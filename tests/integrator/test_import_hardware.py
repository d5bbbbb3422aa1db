"""`mulinex-gen import-hardware`: an existing <ros2_control> tag of the pi3hat plugin becomes
the description's hardware section; what has no home is reported, the rest of the file is
kept as it was."""

from __future__ import annotations

import math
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
        # an old name next to today's: today's value wins
        "not imported: <hardware> param main_timeout: the plugin's old name of timeout_ns, "
        "which the tag also gives (that value is imported)",
        "not imported: joint LF_HFE param p_offset: the plugin's old name of position_offset, "
        "which the tag also gives (that value is imported)",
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


# A tag in the style of the plugin before its rewrite (the robots' 8DOF tags), written here:
# old names only, no types, no resolutions, the IMU mounting in radians.
OLD_TAG = README_TAG.split('      <param name="timeout_ns">')[0] + """\
{hardware}    </hardware>
{joints}  </ros2_control>
</robot>
"""

OLD_JOINT = """\
    <joint name="{name}">
      <param name="id">{id}</param>
      <param name="bus">3</param>
      <param name="motor_transmission">9.0</param>
      <param name="sec_enc_transmission">0.0</param>
      <param name="KP">200</param>
      <param name="KD">0.95</param>
      <param name="KI">0.0</param>
      <param name="i_limit">0.5</param>
      <param name="p_lim_max">{limit}</param>
      <param name="p_lim_min">-{limit}</param>
      <param name="p_offset">{offset}</param>
      <param name="max_vel">{velocity}</param>
      <param name="max_torque">15.0</param>
    </joint>
"""
OLD_HARDWARE = {"main_timeout": "1000000", "can_timeout": "40000", "rcv_timeout": "30000",
                "attitude": "1", "b2imu_pos_x": "0.1", "b2imu_pos_y": "0", "b2imu_pos_z": "0",
                "b2imu_roll": "0", "b2imu_pitch": "7.0", "b2imu_yaw": "1.5707963267948966",
                "acc_correction": "1"}
OLD_TAG = OLD_TAG.replace("{hardware}", "".join(
    f'      <param name="{k}">{v}</param>\n' for k, v in OLD_HARDWARE.items()))
OLD_TAG = OLD_TAG.replace("{joints}", OLD_JOINT.format(
    name="LF_HFE", id=2, limit=2.0, offset=0.0, velocity=10.0) + OLD_JOINT.format(
    name="LF_KFE", id=3, limit=2.5, offset=0.1059179, velocity=12.0))

OLD_DESCRIPTION = DESCRIPTION.replace("second_encoder_joints: [LF_KFE]\ndistributors: [dist]\n", "")


def _write_old(tmp_path: Path, tag_text: str) -> tuple[Path, Path]:
    robot, tag = _write(tmp_path)
    urdf = REPO / "robots/quadruped/urdf/quadruped.urdf.xacro"
    (robot / "robot.yaml").write_text(OLD_DESCRIPTION.format(urdf=urdf), encoding="utf-8")
    tag.write_text(tag_text, encoding="utf-8")
    return robot, tag


def test_an_old_tag_keeps_its_calibration_under_todays_names(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    robot, tag = _write_old(tmp_path, OLD_TAG)
    assert main(["import-hardware", str(robot), "--from", str(tag), "-v"]) == 0
    out, err = capsys.readouterr()
    hardware = yaml.safe_load((robot / "robot.yaml").read_text(encoding="utf-8"))["hardware"]
    assert hardware == {
        "profile": "pi3hat", "system_name": "Bench",
        # rcv_timeout was the old plugin's rx_extra_wait_ns; b2imu_yaw pi/2 rad is 90 degrees,
        # b2imu_pitch 7 rad (more than a turn) the same rotation as 41.07 degrees
        "pi3hat": {"timeout_ns": 1000000, "min_tx_wait_ns": 40000, "rx_extra_wait_ns": 30000,
                   "request_attitude": True, "mounting_deg_roll": 0.0,
                   "mounting_deg_pitch": math.remainder(math.degrees(7.0), 360),  # 41.07
                   "mounting_deg_yaw": 90.0},
        # no resolutions: the old plugin's query format was fixed, the defaults apply
        "motor_defaults": {"transmission": 9.0, "kp": 200.0, "kd": 0.95, "ilimit": 0.5,
                           "limits": {"max_effort": 15.0}},
        "motors": {"LF_HFE": {"id": 2, "bus": 3,
                              "limits": {"min_position": -2.0, "max_position": 2.0,
                                         "max_velocity": 10.0}},
                   "LF_KFE": {"id": 3, "bus": 3, "position_offset": 0.1059179,
                              "limits": {"min_position": -2.5, "max_position": 2.5,
                                         "max_velocity": 12.0}}},
    }
    reported = [line for line in err.splitlines() if line.startswith("not imported: ")]
    assert reported == [
        f"not imported: <hardware> param b2imu_pos_{axis}: the old plugin's IMU position "
        f"along the base's {axis} axis [m], read only by its commented-out acceleration "
        "correction; today's plugin has no counterpart" for axis in "xyz"] + [
        "not imported: <hardware> param acc_correction: the old plugin's switch adding "
        "gravity back to the IMU acceleration in its own IMU processing (today's plugin "
        "passes the pi3hat's attitude on as it is); today's plugin has no counterpart"]
    renamed = [line.removeprefix("note: old param ").split(" (")[0]
               for line in out.splitlines() if line.startswith("note: old param ")]
    assert renamed == [
        "motor_transmission -> actuator_trasmission", "sec_enc_transmission -> "
        "second_encoder_trasmission", "p_lim_max -> max_pos_limit", "p_lim_min -> "
        "min_pos_limit", "p_offset -> position_offset", "max_vel -> max_velocity",
        "max_torque -> max_effort", "i_limit -> ilimit", "main_timeout -> timeout_ns",
        "can_timeout -> min_tx_wait_ns", "rcv_timeout -> rx_extra_wait_ns",
        "attitude -> request_attitude", "b2imu_roll -> mounting_deg_roll",
        "b2imu_pitch -> mounting_deg_pitch", "b2imu_yaw -> mounting_deg_yaw"]
    assert ("note: old param max_torque -> max_effort (motor key limits.max_effort; 2 joints): "
            "joint torque limit [Nm]; the old plugin sent it over the transmission as moteus "
            "maximum_torque (bounding the whole torque), today's clamps the feed-forward "
            "torque to it\n") in out
    assert ("note: old param b2imu_yaw -> mounting_deg_yaw (hardware.pi3hat.mounting_deg_yaw, "
            "times 57.2958; <hardware>): IMU mounting yaw [rad] (Eigen::AngleAxis; today in "
            "degrees, wrapped to +-180)\n") in out
    assert main(["validate", str(robot)]) == 0


def test_an_old_tag_without_gains_and_limits_validates(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The robots' oldest tags (mulinex_urdf) give only id, bus and transmissions: the
    limits the tag never sets are the URDF's, not the parser's 0; the IMU mounting of a
    tag with attitude 0 was never read."""
    joint = ('    <joint name="{name}">\n      <param name="id">{id}</param>\n'
             '      <param name="bus">1</param>\n'
             '      <param name="motor_transmission">9.0</param>\n'
             '      <param name="sec_enc_transmission">0.0</param>\n    </joint>\n')
    text = OLD_TAG.replace('<param name="attitude">1</param>', '<param name="attitude">0</param>')
    head, tail = text.split("    <joint", 1)[0], "  </ros2_control>\n</robot>\n"
    text = head + joint.format(name="LF_HFE", id=2) + joint.format(name="LF_KFE", id=3) + tail
    robot, tag = _write_old(tmp_path, text)
    assert main(["import-hardware", str(robot), "--from", str(tag), "-v"]) == 0
    out, err = capsys.readouterr()
    hardware = yaml.safe_load((robot / "robot.yaml").read_text(encoding="utf-8"))["hardware"]
    assert hardware["pi3hat"] == {"timeout_ns": 1000000, "min_tx_wait_ns": 40000,
                                  "rx_extra_wait_ns": 30000, "request_attitude": False}
    assert hardware["motor_defaults"] == {"transmission": 9.0, "kp": 0.0, "kd": 0.0}
    assert hardware["motors"] == {"LF_HFE": {"id": 2, "bus": 1}, "LF_KFE": {"id": 3, "bus": 1}}
    assert [line for line in err.splitlines() if line.startswith("not imported: ")] == [
        f"not imported: <hardware> param {name}: not read by the old plugin (attitude is 0)"
        for name in ("b2imu_pos_x", "b2imu_pos_y", "b2imu_pos_z", "b2imu_roll", "b2imu_pitch",
                     "b2imu_yaw", "acc_correction")]
    assert ("note: joint LF_KFE: the tag gives no max_effort (nor max_torque): the URDF effort "
            "limit applies\n") in out
    assert ("note: the tag sets no query resolution (the old plugin's format was fixed): the "
            "description's defaults apply\n") in out
    assert main(["validate", str(robot)]) == 0


def test_legs_and_wheels_from_two_tags_with_renamed_joints(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The robots keep their legs' and their wheels' motors in separate tags, and name the
    wheels otherwise than the URDF does: each tag is read with its own carry-over, `--joint`
    renames, and a name the description lacks gets the rename it probably needs."""
    robot, tag = _write_old(tmp_path, OLD_TAG.replace(OLD_JOINT.format(
        name="LF_KFE", id=3, limit=2.5, offset=0.1059179, velocity=12.0), ""))
    head, tail = OLD_TAG.split("    <joint", 1)[0], "  </ros2_control>\n</robot>\n"
    knee = OLD_JOINT.format(name="LF_KNEE", id=3, limit=2.5, offset=0.1059179, velocity=12.0)
    second = tmp_path / "knees.urdf.xacro"
    second.write_text(head.replace("Bench", "Knees") + knee.replace(
        '      <param name="max_torque">15.0</param>\n', "") + tail, encoding="utf-8")
    assert main(["import-hardware", str(robot), "--from", str(tag), "--from", str(second),
                 "--print"]) == 0
    _, err = capsys.readouterr()
    assert "not imported: joint LF_KNEE: not a motor of the description; if it is LF_KFE, " \
        "add --joint LF_KNEE=LF_KFE\n" in err
    assert main(["import-hardware", str(robot), "--from", str(tag), "--from", str(second),
                 "--joint", "LF_KNEE=LF_KFE", "--joint", "RF_KNEE=RF_KFE", "-v"]) == 0
    out, err = capsys.readouterr()
    hardware = yaml.safe_load((robot / "robot.yaml").read_text(encoding="utf-8"))["hardware"]
    assert hardware["motors"]["LF_KFE"]["id"] == 3
    # its own tag sets no max_torque: not carried over from the first tag's LF_HFE (15 Nm),
    # so the URDF's effort limit (20 Nm) applies: the key is left out
    assert hardware["motors"]["LF_HFE"]["limits"]["max_effort"] == 15.0
    assert "max_effort" not in hardware["motors"]["LF_KFE"].get("limits", {})
    assert "max_effort" not in hardware["motor_defaults"].get("limits", {})
    assert "note: joint LF_KNEE of the tag read as LF_KFE (--joint)\n" in out
    assert "not imported: --joint RF_KNEE=RF_KFE: the tag has no joint RF_KNEE\n" in err
    assert main(["validate", str(robot)]) == 0
