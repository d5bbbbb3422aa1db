"""`mulinex-gen import-params`: a robot running the hand-written controller migrates."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from generator.cli.main import main
from generator.pipeline import describe

REPO = Path(__file__).resolve().parents[2]
IGNORED = {"description", "source", "source_label", "urdf"}

SEED_CONFIG = """\
controller_manager:
  ros__parameters:
    update_rate: 250
    omni_controller:
      type: omni_controller/OmniController
omni_controller:
  ros__parameters:
    wheel_joints:
      LF: LF_WHEEL_JNT
      LH: LH_WHEEL_JNT
      RF: RF_WHEEL_JNT
      RH: RH_WHEEL_JNT
    joints: [LF_HFE, LF_KFE, LH_HFE, LH_KFE, RF_HFE, RF_KFE, RH_HFE, RH_KFE]
    distributor_names: [dist_front]
    second_encoder_joints: [LF_KFE]
    feet_type: mecanum
    wheel_rad: 0.05
    mecanum_angle: 135.0
    input_frequency: 50
    BestEffort_QOS: false
    sim: false
    pub_odom: true
    pub_performance: false
    homing_phases: [1.5]
    homing_config:
      LF_HFE: {qi: 0.0, qf: 0.5}
      LF_KFE: {qi: 0.0, qf: -1.1}
      LH_HFE: {qf: -0.5}
      LH_KFE: {qf: 1.1}
      RF_HFE: {qf: 0.5}
      RF_KFE: {qf: -1.1}
      RH_HFE: {qf: -0.5}
      RH_KFE: {qf: 1.1}
    wheel_mode: ik
    safety:
      enabled: true
      battery_min_voltage: 20.0
      joints_reference_timeout: 0.25
      frobnicate: 3
    mystery_gain: 1.0
"""


def _model(path: Path) -> dict[str, Any]:
    result = describe(path)
    assert result.ok, [d.format() for d in result.diagnostics]
    assert result.robot is not None
    data = result.robot.to_json()
    return {k: v for k, v in data.items() if k not in IGNORED}


def test_generated_omnicar_config_imports_back_to_an_equivalent_description(
        tmp_path: Path) -> None:
    config = REPO / "generated/omnicar/omnicar_controller/config/omnicar_controllers.yaml"
    urdf = REPO / "robots/omnicar/urdf/omnicar.urdf.xacro"
    code = main(["import-params", str(config), "--name", "omnicar", "--urdf", str(urdf),
                 "--robots-dir", str(tmp_path)])
    assert code == 0
    imported, original = _model(tmp_path / "omnicar"), _model(REPO / "robots/omnicar")
    # the motor table is not in a parameter file: the import runs on mock hardware with the
    # same interfaces until `mulinex-gen import-hardware` fills it (test_import_hardware.py)
    assert (imported["hardware"]["profile"], imported["hardware"]["interfaces"]) == (
        "mock", original["hardware"]["interfaces"])
    # command.chainable is the controller's class, not a parameter: the import is the plain
    # controller (omni_controller's), whatever the generated one was
    assert (imported["command"].pop("chainable"), original["command"].pop("chainable")) == (
        False, True)
    assert {k: v for k, v in imported.items() if k != "hardware"} == {
        k: v for k, v in original.items() if k != "hardware"}


def test_a_seed_parameter_file_migrates_and_unknown_parameters_are_reported(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    config = tmp_path / "omni.yaml"
    config.write_text(SEED_CONFIG)
    robots = REPO / "robots/omniquad/urdf"
    code = main(["import-params", str(config), "--name", "mulinex", "--urdf",
                 str(robots / "omniquad.urdf.xacro"), "--package",
                 f"mulinex_description={robots / 'mulinex_description'}",
                 "--robots-dir", str(tmp_path / "robots")])
    err = capsys.readouterr().err
    assert "not imported: mystery_gain" in err
    assert "not imported: safety.frobnicate" in err
    assert "wheel_mode" not in err and "safety.enabled" not in err
    # omniquad's xacro has a default for `feet`, so the import validates as written
    assert code == 0, err
    model = _model(tmp_path / "robots/mulinex")
    assert model["ros"]["update_rate"] == 250
    assert model["wheels"]["drive"] == "mecanum"
    assert model["wheels"]["radius"] == 0.05
    assert model["command"] == {"input_frequency": 50.0, "best_effort_qos": False,
                                "deadline_misses_to_inactive": 10, "deadline_qos": True,
                                "joints_reference_timeout": 0.25,
                                "wheels_reference_timeout": 0.5, "twist_stamped": False,
                                # omni_controller's stream loss, which the joystick expects
                                "on_stream_loss": "inactive",
                                # omni_controller's plain ControllerInterface
                                "chainable": False}
    # pub_odom: omni_controller's TwistStamped ~/odom, the migration default
    rates = model["publish"].pop("rates")
    assert model["publish"] == {"odometry": True, "performance": False, "pose": False}
    assert rates and all(rate == 0.0 for _, rate in rates)  # the seed's: every cycle
    # the seed's one-phase homing: a posture named homing, every joint (0.0 where unset)
    (homing,) = model["postures"]
    assert (homing["name"], homing["service"], homing["lock_wheels"]) == (
        "homing", "homing_srv", True)
    assert homing["segments"] == [{"duration": 1.5, "targets": {
        "LF_HFE": 0.5, "LF_KFE": -1.1, "LH_HFE": -0.5, "LH_KFE": 1.1, "RF_HFE": 0.5,
        "RF_KFE": -1.1, "RH_HFE": -0.5, "RH_KFE": 1.1}}]
    assert (model["safety"]["enabled"], model["safety"]["battery_min_voltage"]) == (True, 20.0)
    assert model["wheels"]["mode"] == "ik"
    assert model["second_encoder_joints"] == ["LF_KFE"]
    text = (tmp_path / "robots/mulinex/robot.yaml").read_text()
    assert "# not imported (no description key): mystery_gain" in text
    assert "radius: 0.05  # wheel_rad" in text
    assert "battery_min_voltage: 20.0  # safety.battery_min_voltage" in text


TODAY_CONFIG = """\
controller_manager:
  ros__parameters:
    update_rate: 500
omni_controller:
  ros__parameters:
    wheel_joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
    joints: [LF_HFE, LF_KFE, LH_HFE, LH_KFE, RF_HFE, RF_KFE, RH_HFE, RH_KFE]
    rest_duration: 4.0
    stand_duration: 6.0
    joint_targets:
      LF_HFE: { q_rest: 0.0, q_stand: 0.5 }
      LF_KFE: { q_rest: 0.0, q_stand: -1.1 }
      LH_HFE: { q_rest: 0.0, q_stand: -0.5 }
      LH_KFE: { q_rest: 0.0, q_stand: 1.1 }
      RF_HFE: { q_rest: 0.0, q_stand: 0.5 }
      RF_KFE: { q_rest: 0.0, q_stand: -1.1 }
      RH_HFE: { q_rest: 0.0, q_stand: -0.5 }
      RH_KFE: { q_stand: 1.1 }
    wheel_mode: direct
    feet_type: mecanum
    velocity_lpf: {enabled: true, cutoff_freq: 1.2}
    twist_max_x: 0.4
    twist_max_y: 0.3
    twist_max_z: 0.9
    sim: true
    sim_kp: 50.0
    sim_kd: 1.0
    safety:
      enabled: true
      temp_warning_threshold: 48.0
      critical_strategy: default_config
      damping_duration: 4.0
      heartbeat_timeout: 0.5
      wheels_reference_timeout: 0.3
      default_config:
        LF_HFE: { q: 0.1 }
"""


def test_todays_controller_parameters_all_map(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    """rest/stand transitions, wheel_mode, velocity_lpf, twist_max_*, safety.*: nothing is left
    unmapped, and each lands where the generated controller reads it again."""
    config = tmp_path / "omni.yaml"
    config.write_text(TODAY_CONFIG)
    robots = REPO / "robots/omniquad/urdf"
    code = main(["import-params", str(config), "--name", "today", "--urdf",
                 str(robots / "omniquad.urdf.xacro"), "--package",
                 f"mulinex_description={robots / 'mulinex_description'}",
                 "--robots-dir", str(tmp_path / "robots")])
    err = capsys.readouterr().err
    assert "not imported" not in err
    assert code == 0, err
    model = _model(tmp_path / "robots/today")
    rest, stand = model["postures"]
    assert (rest["name"], rest["segments"][0]["duration"], rest["end_kp_scale"]) == (
        "rest", 4.0, 0.0)
    assert set(rest["segments"][0]["targets"].values()) == {0.0}
    assert (stand["name"], stand["segments"][0]["duration"], stand["end_kp_scale"]) == (
        "stand", 6.0, 1.0)
    assert stand["segments"][0]["targets"]["RH_KFE"] == 1.1
    assert model["wheels"]["mode"] == "direct"
    assert model["wheels"]["twist_filter"] == {"enabled": True, "cutoff_frequency": 1.2}
    assert model["wheels"]["twist_limits"] == {"x": 0.4, "y": 0.3, "z": 0.9}
    s = model["safety"]
    assert (s["temp_warning_threshold"], s["critical_strategy"], s["damping_duration"],
            s["heartbeat_timeout"]) == (48.0, "default_config", 4.0, 0.5)
    # default_config: the given target, the rest posture's elsewhere (as omni_controller)
    assert s["default_config"]["LF_HFE"] == 0.1 and s["default_config"]["RH_KFE"] == 0.0
    assert model["command"]["wheels_reference_timeout"] == 0.3


def test_missing_controller_section_is_reported(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    config = tmp_path / "other.yaml"
    config.write_text("arm_controller:\n  ros__parameters: {joints: [a]}\n")
    code = main(["import-params", str(config), "--name", "x", "--urdf",
                 str(REPO / "robots/omnicar/urdf/omnicar.urdf.xacro"),
                 "--robots-dir", str(tmp_path / "robots")])
    assert code == 1
    assert "no `omni_controller: ros__parameters:` section (top-level keys: " \
        "arm_controller)" in capsys.readouterr().err


def test_a_generated_controllers_publish_rates_import_as_the_description_key() -> None:
    """publish_rates.<topic> below the controller rate -> publish.rates; 0 (every cycle, the
    default) is left out, so an all-zero table writes nothing."""
    from generator.integrate import migrate

    rates = {"publish_rates": {"joints_state": 50.0, "joints_command": 0.0, "performance": 10}}
    assert [(i.key, i.value) for i in migrate._rates(rates)] == [
        ("rates", "{joints_state: 50.0, performance: 10}")]
    assert migrate._rates({"publish_rates": {"joints_state": 0.0}}) == ()
