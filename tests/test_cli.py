"""The `mulinex-gen` command line: exit codes, what goes to stdout and stderr.

Commands run in-process through generator.cli.main (fast); a subprocess is used only where
the contract is about the process itself (no traceback, the exit status of the program).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from generator import __version__
from generator.cli import main as cli

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES_OK = [
    "ok: robots/hexacar (6 wheels mecanum, 0 joints)",
    "ok: robots/kiwi (3 wheels omni, 0 joints)",
    "ok: robots/octocar (8 wheels rollers, 0 joints)",
    "ok: robots/omnicar (4 wheels mecanum, 0 joints)",
    "ok: robots/omniquad (4 wheels mecanum, 8 joints)",
    "ok: robots/quadruped (no wheels, 12 joints)",
    "ok: robots/skidsteer (4 wheels differential, 0 joints)",
]
INVALID = "tests/invalid/posture_target_outside_limits.yaml"


@pytest.fixture(autouse=True)
def in_repo_root(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of `mulinex-gen argv...`, argparse exits included."""
    try:
        code = cli.main(list(argv))
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 2
    out, err = capsys.readouterr()
    return code, out, err


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    assert run(capsys, "--version") == (0, f"mulinex-gen {__version__}\n", "")


def test_help(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "--help")
    assert (code, err) == (0, "")
    assert out.startswith("usage: mulinex-gen [-h] [--version] COMMAND ...")
    for command in cli.COMMANDS:
        assert f"    {command}" in out


@pytest.mark.parametrize("command", sorted(cli.COMMANDS))
def test_help_of_each_subcommand(capsys: pytest.CaptureFixture[str], command: str) -> None:
    code, out, err = run(capsys, command, "--help")
    assert (code, err) == (0, "")
    assert out.startswith(f"usage: mulinex-gen {command} [-h]")


def test_schema_prints_the_schema_file(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "schema")
    assert (code, err) == (0, "")
    expected = json.loads((ROOT / "schemas/robot.schema.json").read_text(encoding="utf-8"))
    assert json.loads(out) == expected


def test_validate_all_examples_by_default(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "validate")
    assert (code, err) == (0, "")
    assert out.splitlines() == EXAMPLES_OK


def test_validate_given_paths(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "validate", "robots/skidsteer", "robots/omnicar/robot.yaml")
    assert (code, err) == (0, "")
    assert out.splitlines() == [EXAMPLES_OK[6], EXAMPLES_OK[3]]


def test_validate_verbose_prints_notes(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "validate", "-v", "robots/omnicar")
    assert (code, out) == (0, EXAMPLES_OK[3] + "\n")
    assert all(": info: " in line for line in err.splitlines())
    assert err.startswith("robots/omnicar/robot.yaml:23:52: wheels.joints.RF: info: ")


def test_validate_an_invalid_description(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "validate", INVALID)
    assert (code, out) == (1, "")
    assert err == (f"{INVALID}:11:35: postures.stand.joints.LF_HFE: 2.5 is outside the URDF "
                   "limits [-2.1, 2.1] of joint LF_HFE; choose a value inside them\n")


def test_validate_valid_and_invalid_together(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "validate", "robots/quadruped", INVALID)
    assert code == 1
    assert out.splitlines() == [EXAMPLES_OK[5]]
    assert len(err.splitlines()) == 1 and err.startswith(f"{INVALID}:11:35: ")


def test_validate_dump_model(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "validate", "--dump-model", "robots/omniquad")
    assert (code, err) == (0, "")
    models = json.loads(out)
    assert list(models) == ["omniquad"]
    m = models["omniquad"]
    assert m["name"] == "omniquad"
    assert m["source"] == str(ROOT / "robots/omniquad/robot.yaml")
    assert m["source_label"] == "robots/omniquad/robot.yaml"
    assert m["urdf"]["args"] == {"feet": "mecanum"}
    assert m["wheels"]["drive"] == "mecanum"
    assert [w["joint"] for w in m["wheels"]["wheels"]] == [
        "LF_WHEEL_JNT", "LH_WHEEL_JNT", "RF_WHEEL_JNT", "RH_WHEEL_JNT"]
    assert [w["left"] for w in m["wheels"]["wheels"]] == [True, True, False, False]
    assert m["joints"] == ["LF_HFE", "LF_KFE", "LH_HFE", "LH_KFE",
                           "RF_HFE", "RF_KFE", "RH_HFE", "RH_KFE"]
    assert m["second_encoder_joints"] == ["LF_KFE", "LH_KFE", "RF_KFE", "RH_KFE"]
    assert m["distributors"] == ["dist_front", "dist_rear"]
    assert [p["name"] for p in m["postures"]] == ["rest", "stand", "homing"]
    assert m["postures"][2]["segments"][0] == {"duration": 2.0, "targets": {
        "LF_HFE": 0.3, "LF_KFE": -0.6, "LH_HFE": -0.3, "LH_KFE": 0.6,
        "RF_HFE": 0.3, "RF_KFE": -0.6, "RH_HFE": -0.3, "RH_KFE": 0.6}}
    assert m["safety"]["critical_strategy"] == "damping"
    assert m["ros"] == {"distro": "jazzy", "controller_name": "omni_controller",
                        "update_rate": 500, "messages_package": "pi3hat_moteus_int_msgs"}
    assert (m["hardware"]["profile"], m["hardware"]["interfaces"]) == ("pi3hat", "pi3hat")
    assert m["hardware"]["motors"][0]["joint"] == "LF_WHEEL_JNT"
    assert (m["hardware"]["motors"][0]["id"], m["hardware"]["motors"][0]["bus"]) == (9, 3)
    assert m["command"] == {"input_frequency": 100.0, "best_effort_qos": True,
                            "deadline_misses_to_inactive": 10, "deadline_qos": True,
                            "joints_reference_timeout": 0.5, "wheels_reference_timeout": 0.5,
                            "twist_stamped": False, "on_stream_loss": "inactive",
                            "chainable": False}
    assert [(x["name"], x["role"], x["second_encoder"]) for x in m["motors"]][3:6] == [
        ("RH_WHEEL_JNT", "wheel", False), ("LF_HFE", "joint", False),
        ("LF_KFE", "joint", True)]
    facts = m["urdf_facts"]
    assert facts["root_link"] == "base_footprint"  # above base_link, without inertia
    assert facts["joints"]["LF_HFE"]["limits"] == {
        "lower": -2.1, "upper": 2.1, "effort": 20.0, "velocity": 20.0}
    assert facts["joints"]["LF_WHEEL_JNT"]["axis"] == [0.0, -1.0, 0.0]
    assert len(facts["xml_sha256"]) == 64


def test_dump_model_of_an_invalid_description(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "validate", "--dump-model", INVALID)
    assert (code, json.loads(out)) == (1, {})
    assert err.startswith(f"{INVALID}:11:35: ")


def test_missing_path_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert run(capsys, "validate", "robots/nothing") == (
        2, "", "mulinex-gen: error: no robot description at robots/nothing (expected a "
        "directory containing robot.yaml, or the file itself)\n")


def test_no_robots_below_the_working_directory(
        capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)
    assert run(capsys, "validate") == (
        2, "", "mulinex-gen: error: no robots/*/robot.yaml below the current directory; "
        "pass PATH\n")


def test_unknown_subcommand(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "frobnicate")
    assert (code, out) == (2, "")
    assert err.splitlines()[-1].startswith(
        "mulinex-gen: error: argument COMMAND: invalid choice: 'frobnicate'")


def test_no_subcommand(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys)
    assert (code, out) == (2, "")
    assert err.splitlines()[-1] == (
        "mulinex-gen: error: the following arguments are required: COMMAND")


def test_usage_error_process_contract() -> None:
    """The program itself: exit status 2, one line on stderr, no traceback."""
    proc = subprocess.run(
        [sys.executable, "-m", "generator", "validate", "robots/nothing", "robots/omnicar"],
        cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert (proc.returncode, proc.stdout) == (2, "")
    assert proc.stderr.splitlines() == [
        "mulinex-gen: error: no robot description at robots/nothing (expected a directory "
        "containing robot.yaml, or the file itself)"]


def test_an_internal_error_is_exit_3_and_never_drift(capsys: pytest.CaptureFixture[str],
                                                     monkeypatch: pytest.MonkeyPatch,
                                                     tmp_path: Path) -> None:
    """A fault of the tool (here: rendering raises) is not an invalid description (1) nor,
    for `check`, an out-of-date tree: exit 3 with "internal error", what failed and where."""
    from generator.render import assemble

    def broken(*_: object) -> None:
        raise KeyError("v.posture_kinematics")
    monkeypatch.setattr(assemble, "robot_output", broken)
    # an empty --out: nothing recorded, so the robot is described and rendered
    code, out, err = run(capsys, "check", "--out", str(tmp_path), "robots/skidsteer")
    assert code == 3
    assert err.startswith("mulinex-gen: internal error in `check`: KeyError: "
                          "'v.posture_kinematics' at pipeline.py:")
    assert "out of date" not in out + err
    assert "please report it" in err
    monkeypatch.setenv("MULINEX_GEN_TRACEBACK", "1")
    with pytest.raises(KeyError):
        cli.main(["check", "--out", str(tmp_path), "robots/skidsteer"])
