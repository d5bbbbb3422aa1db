"""`mulinex-gen import-params` with ros2_controllers' drive controllers: a diff_drive_controller
and a mecanum_drive_controller parameter file import into valid descriptions, one note per
mapped name, every name without a counterpart reported by name."""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

import pytest

from generator.cli.main import main
from generator.integrate import migrate_r2c
from generator.pipeline import describe

REPO = Path(__file__).resolve().parents[2]

DIFF_DRIVE = """\
controller_manager:
  ros__parameters:
    update_rate: 200
diff_cont:
  ros__parameters:
    left_wheel_names: ["left_front_wheel_joint", "left_rear_wheel_joint"]
    right_wheel_names: ["right_front_wheel_joint", "right_rear_wheel_joint"]
    wheel_separation: 0.35
    wheels_per_side: 2
    wheel_radius: 0.05
    wheel_separation_multiplier: 1.0
    publish_rate: 50.0
    odom_frame_id: odom
    base_frame_id: base_link
    pose_covariance_diagonal: [0.001, 0.001, 0.001, 0.001, 0.001, 0.01]
    open_loop: false
    enable_odom_tf: true
    cmd_vel_timeout: 0.25
    use_stamped_vel: false
    linear.x.has_velocity_limits: true
    linear.x.has_acceleration_limits: true
    linear.x.max_velocity: 1.0
    linear.x.min_velocity: -1.0
    linear.x.max_acceleration: 1.0
    linear.x.max_deceleration: 2.0
    linear.x.max_jerk: 8.0
    angular:
      z:
        has_acceleration_limits: false
        max_velocity: 1.5
        max_acceleration: 3.0
"""
DIFF_MAPPED = {
    "left_wheel_names", "right_wheel_names", "wheel_separation", "wheels_per_side",
    "wheel_radius", "wheel_separation_multiplier", "base_frame_id", "cmd_vel_timeout",
    "linear.x.has_velocity_limits", "linear.x.has_acceleration_limits", "linear.x.max_velocity",
    "linear.x.min_velocity", "linear.x.max_acceleration", "linear.x.max_deceleration",
    "linear.x.max_jerk", "angular.z.has_acceleration_limits", "angular.z.max_velocity",
    "publish_rate", "odom_frame_id", "open_loop", "enable_odom_tf", "use_stamped_vel"}
DIFF_MISSING = {"pose_covariance_diagonal", "angular.z.max_acceleration"}

MECANUM = """\
mecanum_drive_controller:
  ros__parameters:
    reference_timeout: 0.7
    front_left_wheel_command_joint_name: "LF_WHEEL_JNT"
    front_right_wheel_command_joint_name: "RF_WHEEL_JNT"
    rear_right_wheel_command_joint_name: "RH_WHEEL_JNT"
    rear_left_wheel_command_joint_name: "LH_WHEEL_JNT"
    kinematics:
      base_frame_offset: {x: 0.0, y: 0.0, theta: 0.0}
      wheels_radius: 0.05
      sum_of_robot_center_projection_on_X_Y_axis: 0.423
    base_frame_id: "base_link"
    odom_frame_id: "odom"
    enable_odom_tf: false
    twist_covariance_diagonal: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
    linear:
      x: {max_velocity: 0.8, max_acceleration: 1.2, max_deceleration: 2.4, max_jerk: 12.0}
      y: {max_velocity: 0.6, max_acceleration: 1.0}
    angular.z.max_velocity: 1.4
    interface_name: velocity
"""
MECANUM_MISSING = {"kinematics.sum_of_robot_center_projection_on_X_Y_axis",
                   "twist_covariance_diagonal", "interface_name"}


def _import(tmp_path: Path, text: str, controller: str, urdf: str,
            capsys: pytest.CaptureFixture[str]) -> tuple[dict[str, Any], str, set[str]]:
    config = tmp_path / "controllers.yaml"
    config.write_text(text, encoding="utf-8")
    code = main(["import-params", str(config), "--controller", controller, "--name", "bot",
                 "--urdf", str(REPO / urdf), "--robots-dir", str(tmp_path / "robots")])
    err = capsys.readouterr().err
    assert code == 0, err
    result = describe(tmp_path / "robots" / "bot")
    assert result.ok and result.robot is not None, [d.format() for d in result.diagnostics]
    reported = set(re.findall(r"not imported: (\S+) \(", err))
    return result.robot.to_json(), (tmp_path / "robots/bot/robot.yaml").read_text(), reported


def _notes(text: str) -> list[str]:
    """The names of the `# <name> -> <where>` notes, in file order."""
    return re.findall(r"^# (\S+) -> ", text, flags=re.MULTILINE)


def test_a_diff_drive_controller_file_imports_into_a_valid_description(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model, text, reported = _import(tmp_path, DIFF_DRIVE, "diff_cont",
                                    "robots/skidsteer/urdf/skidsteer.urdf.xacro", capsys)
    w = model["wheels"]
    assert (w["drive"], w["radius"], w["geometry"]) == ("differential", 0.05,
                                                        {"track_width": 0.35})
    assert [(x["position"], x["joint"]) for x in w["wheels"]] == [
        ("LEFT", "left_front_wheel_joint"), ("LEFT", "left_rear_wheel_joint"),
        ("RIGHT", "right_front_wheel_joint"), ("RIGHT", "right_rear_wheel_joint")]
    assert w["twist_limits"] == {"x": 1.0, "y": 0.5, "z": 1.5}
    assert w["motion_limits"]["x"] == {"acceleration": 1.0, "deceleration": 2.0, "jerk": 8.0}
    # has_acceleration_limits: false: angular.z.max_acceleration does not limit in R2C either
    assert w["motion_limits"]["z"] == {"acceleration": 0.0, "deceleration": 0.0, "jerk": 0.0}
    assert model["command"]["wheels_reference_timeout"] == 0.25
    assert model["ros"]["update_rate"] == 200
    notes = _notes(text)
    assert sorted(notes) == sorted(DIFF_MAPPED)  # one note per mapped name
    assert reported == DIFF_MISSING
    # the pose odometry, as the drive controllers publish it: rate, frame, transform, source
    assert model["publish"]["odometry"] and model["publish"]["pose"]
    assert {k: model["odometry"][k] for k in ("publish_rate", "odom_frame_id", "enable_odom_tf",
                                              "source")} == {
        "publish_rate": 50.0, "odom_frame_id": "odom", "enable_odom_tf": True,
        "source": "position"}  # open_loop false: from the wheels, their positions by default
    assert model["command"]["twist_stamped"] is False  # use_stamped_vel
    assert ("# not imported (the pose covariance is propagated from the kinematics and "
            "odometry.wheel_rate_noise): pose_covariance_diagonal") in text


def test_a_mecanum_drive_controller_file_imports_into_a_valid_description(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model, text, reported = _import(tmp_path, MECANUM, "mecanum_drive_controller",
                                    "robots/omnicar/urdf/omnicar.urdf.xacro", capsys)
    w = model["wheels"]
    assert (w["drive"], w["radius"]) == ("mecanum", 0.05)
    assert [(x["position"], x["joint"]) for x in w["wheels"]] == [
        ("LF", "LF_WHEEL_JNT"), ("LH", "LH_WHEEL_JNT"), ("RF", "RF_WHEEL_JNT"),
        ("RH", "RH_WHEEL_JNT")]
    assert w["twist_limits"] == {"x": 0.8, "y": 0.6, "z": 1.4}
    assert w["motion_limits"]["x"] == {"acceleration": 1.2, "deceleration": 2.4, "jerk": 12.0}
    assert w["motion_limits"]["y"]["acceleration"] == 1.0
    assert model["command"]["wheels_reference_timeout"] == 0.7
    assert reported == MECANUM_MISSING
    assert len(_notes(text)) == len(set(_notes(text))) == 19
    assert model["publish"]["pose"]
    assert (model["odometry"]["odom_frame_id"], model["odometry"]["enable_odom_tf"]) == (
        "odom", False)


def test_the_kind_follows_the_parameters() -> None:
    assert migrate_r2c.controller_kind({"left_wheel_names": ["a"]}) == migrate_r2c.DIFF_DRIVE
    assert migrate_r2c.controller_kind({"kinematics": {"wheels_radius": 0.1}}) == \
        migrate_r2c.MECANUM
    assert migrate_r2c.controller_kind({"feet_type": "mecanum"}) is None  # omni_controller
    assert migrate_r2c.flatten({"linear": {"x": {"max_jerk": 1.0}}, "a.b": 2}) == {
        "linear.x.max_jerk": 1.0, "a.b": 2}


def test_a_lateral_limit_on_a_differential_drive_is_reported(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = DIFF_DRIVE + "    linear.y.max_velocity: 0.3\n"
    _, _, reported = _import(tmp_path, text, "diff_cont",
                             "robots/skidsteer/urdf/skidsteer.urdf.xacro", capsys)
    assert "linear.y.max_velocity" in reported


def test_a_generated_config_with_limits_and_saturation_imports_back(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The generated controller's own names (motion_limits.<axis>.max_*, wheel_saturation,
    wheel_saturation_margin) map back to the description keys they came from."""
    robot = tmp_path / "src" / "omnicar"
    shutil.copytree(REPO / "robots" / "omnicar", robot)
    yaml = robot / "robot.yaml"
    yaml.write_text(yaml.read_text().replace(
        "  twist_limits:", "  saturation: clamp_wheels\n  saturation_margin: 0.1\n"
        "  motion_limits: {x: {acceleration: 1.0, jerk: 10.0}, z: {deceleration: 6.0}}\n"
        "  twist_limits:", 1))
    assert main(["generate", "-q", "--out", str(tmp_path / "gen"), str(robot)]) == 0
    config = tmp_path / "gen/omnicar/omnicar_controller/config/omnicar_controllers.yaml"
    code = main(["import-params", str(config), "--name", "omnicar", "--urdf",
                 str(robot / "urdf/omnicar.urdf.xacro"), "--robots-dir",
                 str(tmp_path / "robots")])
    err = capsys.readouterr().err
    assert code == 0, err
    assert "not imported" not in err
    result = describe(tmp_path / "robots" / "omnicar")
    assert result.ok and result.robot is not None
    w = result.robot.wheels
    assert (w.saturation.mode, w.saturation.margin) == ("clamp_wheels", 0.1)
    assert (w.motion_limits.x.acceleration, w.motion_limits.x.jerk) == (1.0, 10.0)
    assert w.motion_limits.z.deceleration == 6.0 and not w.motion_limits.y.limited


@pytest.mark.parametrize(("extra", "source", "prefix"), [
    ("    open_loop: true\n", "open_loop", ""),
    ("    position_feedback: false\n    tf_frame_prefix_enable: true\n", "velocity", "~"),
    ("    tf_frame_prefix_enable: true\n    tf_frame_prefix: robot7\n", "position", "robot7"),
    ("    tf_frame_prefix_enable: false\n    tf_frame_prefix: robot7\n", "position", ""),
])
def test_the_odometry_source_and_the_frame_prefix_follow_the_drive_controller(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: str, source: str,
        prefix: str) -> None:
    """open_loop, else position_feedback (positions by default); tf_frame_prefix_enable with an
    empty prefix is the node's namespace ("~"), as in ros2_controllers."""
    text = DIFF_DRIVE.replace("    open_loop: false\n", "") + extra
    model, _, reported = _import(tmp_path, text, "diff_cont",
                                 "robots/skidsteer/urdf/skidsteer.urdf.xacro", capsys)
    assert (model["odometry"]["source"], model["odometry"]["tf_frame_prefix"]) == (source, prefix)
    assert not {"open_loop", "position_feedback", "tf_frame_prefix_enable",
                "tf_frame_prefix"} & reported
