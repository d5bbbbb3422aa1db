"""`mulinex-gen new`: descriptions scaffolded from URDFs validate as written."""

from __future__ import annotations

import re
import sysconfig
from pathlib import Path

import pytest
import yaml
from exports import OmniExport, omni_export

from generator.cli.main import main
from generator.pipeline import describe

REPO = Path(__file__).resolve().parents[2]
ROBOTS = REPO / "robots"
ERD = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data/robots"

EXAMPLES = {
    # robot: (extra args, expected drive, expected wheel positions, number of joints)
    "omnicar": ([], "mecanum", {"LF": "LF_WHEEL_JNT", "LH": "LH_WHEEL_JNT",
                                 "RF": "RF_WHEEL_JNT", "RH": "RH_WHEEL_JNT"}, 0),
    "omniquad": (["--xacro-arg", "feet=mecanum", "--package",
                  f"mulinex_description={ROBOTS / 'omniquad/urdf/mulinex_description'}",
                  "--drive", "mecanum"], "mecanum",
                 {"LF": "LF_WHEEL_JNT", "LH": "LH_WHEEL_JNT", "RF": "RF_WHEEL_JNT",
                  "RH": "RH_WHEEL_JNT"}, 8),
    "skidsteer": ([], "differential",
                  {"LEFT": ["left_front_wheel_joint", "left_rear_wheel_joint"],
                   "RIGHT": ["right_front_wheel_joint", "right_rear_wheel_joint"]}, 0),
    "quadruped": ([], "none", None, 12),
    # omni wheels without modelled rollers: the user says so; named after the joints,
    # anticlockwise from +x
    "kiwi": (["--drive", "omni"], "omni", {"FRONT": "front_wheel_joint",
                                           "LEFT": "left_wheel_joint",
                                           "RIGHT": "right_wheel_joint"}, 0),
    "hexacar": ([], "mecanum", {"LF": "LF_WHEEL_JNT", "LM": "LM_WHEEL_JNT", "LH": "LH_WHEEL_JNT",
                                "RF": "RF_WHEEL_JNT", "RM": "RM_WHEEL_JNT",
                                "RH": "RH_WHEEL_JNT"}, 0),
    # eight mecanum wheels off a rectangle: roller wheels named after their joints,
    # anticlockwise from +x
    "octocar": ([], "rollers", {n: f"{n}_WHEEL_JNT" for n in ("L1", "L2", "L3", "L4", "R4",
                                                              "R3", "R2", "R1")}, 0),
}


def _new(tmp_path: Path, name: str, urdf: Path, extra: list[str]) -> tuple[int, dict[str, object]]:
    code = main(["new", name, "--urdf", str(urdf), "--robots-dir", str(tmp_path), *extra])
    written = tmp_path / name / "robot.yaml"
    return code, yaml.safe_load(written.read_text())


@pytest.mark.parametrize("robot", sorted(EXAMPLES))
def test_new_on_every_example_urdf_validates(robot: str, tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    extra, drive, positions, n_joints = EXAMPLES[robot]
    urdf = ROBOTS / robot / "urdf" / f"{robot}.urdf.xacro"
    code, data = _new(tmp_path, f"{robot}_new", urdf, extra)
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "Traceback" not in out.err
    wheels = data["wheels"]
    assert isinstance(wheels, dict)
    assert wheels["drive"] == drive
    assert wheels.get("joints") == positions
    assert len(data["joints"]) == n_joints  # type: ignore[arg-type]
    result = describe(tmp_path / f"{robot}_new")
    assert result.ok, [d.format() for d in result.diagnostics]


def test_new_writes_the_schema_modeline_and_comments_every_guess(tmp_path: Path) -> None:
    urdf = ROBOTS / "omnicar/urdf/omnicar.urdf.xacro"
    target = tmp_path / "robots"
    assert main(["new", "car", "--urdf", str(urdf), "--robots-dir", str(target)]) == 0
    text = (target / "car/robot.yaml").read_text()
    first = text.splitlines()[0]
    assert first.startswith("# yaml-language-server: $schema=")
    schema = (target / "car" / first.split("$schema=", 1)[1]).resolve()
    assert schema == REPO / "schemas/robot.schema.json"
    assert "drive: \"mecanum\"  # guess: 4 wheels built of rollers at about 45 deg" in text
    assert text.count("# guess: contact at") == 4
    assert "8 modelled rollers recognised" in text


def test_new_guesses_roller_axes_without_modelled_rollers(tmp_path: Path) -> None:
    """--drive rollers on plain wheels: each wheel's roller axis guessed by the X pattern of
    its quadrant (front left and hind right 135 deg, the others 45), each commented."""
    urdf = ROBOTS / "skidsteer/urdf/skidsteer.urdf.xacro"
    code, data = _new(tmp_path, "car", urdf, ["--drive", "rollers"])
    assert code == 0
    wheels = data["wheels"]
    assert isinstance(wheels, dict)
    assert wheels["roller_axes"] == {"LEFT_FRONT": 135, "LEFT_REAR": 45, "RIGHT_REAR": 135,
                                     "RIGHT_FRONT": 45}
    text = (tmp_path / "car/robot.yaml").read_text()
    assert text.count("# guess: X pattern at (") == 4
    result = describe(tmp_path / "car")
    assert result.ok, [d.format() for d in result.diagnostics]


def test_new_refuses_to_overwrite_without_force(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    urdf = ROBOTS / "skidsteer/urdf/skidsteer.urdf.xacro"
    assert main(["new", "car", "--urdf", str(urdf), "--robots-dir", str(tmp_path)]) == 0
    assert main(["new", "car", "--urdf", str(urdf), "--robots-dir", str(tmp_path)]) == 2
    assert "pass --force" in capsys.readouterr().err
    assert main(["new", "car", "--urdf", str(urdf), "--robots-dir", str(tmp_path),
                 "--force"]) == 0


def test_new_rejects_a_bad_robot_name(tmp_path: Path) -> None:
    urdf = ROBOTS / "skidsteer/urdf/skidsteer.urdf.xacro"
    assert main(["new", "Bad-Name", "--urdf", str(urdf), "--robots-dir", str(tmp_path)]) == 2


@pytest.mark.skipif(not ERD.is_dir(), reason="example-robot-data is a dev dependency")
def test_new_on_tiago_a_differential_base_with_an_arm(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    shipped = ERD / "tiago_description/robots/tiago.urdf"
    # Two caster links have |ixy| > sqrt(ixx iyy): no body has that inertia, it is refused.
    assert main(["new", "tiago", "--urdf", str(shipped), "--robots-dir",
                 str(tmp_path / "shipped")]) == 1
    assert capsys.readouterr().err.count("the inertia matrix is not positive semi-definite") == 2
    urdf = tmp_path / "tiago.urdf"
    urdf.write_text(shipped.read_text(encoding="utf-8").replace(
        'ixx="0.00000002371" ixy="0.00000006119"', 'ixx="0.00000002371" ixy="0"'),
        encoding="utf-8")
    code, data = _new(tmp_path, "tiago", urdf, [])
    assert code == 0
    wheels = data["wheels"]
    assert isinstance(wheels, dict)
    assert wheels["drive"] == "differential"
    assert wheels["joints"] == {"LEFT": ["wheel_left_joint"], "RIGHT": ["wheel_right_joint"]}
    joints = data["joints"]
    assert isinstance(joints, list)
    assert joints[:3] == ["torso_lift_joint", "head_1_joint", "head_2_joint"]
    assert [f"arm_{i}_joint" for i in range(1, 8)] == joints[3:10]
    result = describe(tmp_path / "tiago")
    assert result.ok
    kin = result.kinematics
    assert kin is not None and kin.params is not None
    assert kin.params.track_width == pytest.approx(0.4044, abs=1e-3)
    assert kin.params.radius == pytest.approx(0.0985, abs=1e-3)


@pytest.mark.skipif(not ERD.is_dir(), reason="example-robot-data is a dev dependency")
def test_new_on_centauro_wheels_on_legged_feet(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    shipped = ERD / "centauro_description/urdf/centauro.urdf"
    # Its wheels are revolute without lower/upper (0, 0: "actually continuous", its comment
    # says): refused at each wheel joint, with the fix.
    code, _ = _new(tmp_path / "shipped", "centauro", shipped, [])
    assert code == 1
    refused = [line for line in capsys.readouterr().err.splitlines() if "cannot turn" in line]
    assert [line.split(": ")[1] for line in refused] == [
        f"joint[j_wheel_{i}]" for i in (1, 2, 3, 4)]
    assert 'make it type="continuous" in the URDF' in refused[0]
    urdf = tmp_path / "centauro.urdf"
    urdf.write_text(re.sub(r'(<joint name="j_wheel_\d" type=)"revolute"', r'\1"continuous"',
                           shipped.read_text(encoding="utf-8")), encoding="utf-8")
    code, data = _new(tmp_path, "centauro", urdf, [])
    assert code == 0
    wheels = data["wheels"]
    assert isinstance(wheels, dict)
    assert wheels["joints"] == {"LEFT": ["j_wheel_1", "j_wheel_3"],
                                "RIGHT": ["j_wheel_2", "j_wheel_4"]}
    assert describe(tmp_path / "centauro").ok


@pytest.mark.skipif(not ERD.is_dir(), reason="example-robot-data is a dev dependency")
def test_new_leaves_out_mimic_joints(tmp_path: Path) -> None:
    code, data = _new(tmp_path, "pr2", ERD / "pr2_description/urdf/pr2.urdf", [])
    assert code == 0
    joints = data["joints"]
    assert isinstance(joints, list)
    assert "r_gripper_r_finger_joint" not in joints  # mimics r_gripper_l_finger_joint
    assert "r_gripper_l_finger_joint" in joints
    assert "left out 10 mimic joint(s)" in (tmp_path / "pr2/robot.yaml").read_text()


def test_new_chooses_posture_kinematics_for_wheels_on_legs(tmp_path: Path) -> None:
    extra = EXAMPLES["omniquad"][0]
    code, data = _new(tmp_path, "legs", ROBOTS / "omniquad/urdf/omniquad.urdf.xacro", extra)
    assert code == 0
    assert data["wheels"]["kinematics"] == "posture"  # type: ignore[index]
    text = (tmp_path / "legs" / "robot.yaml").read_text()
    assert "guess: the wheels sit on actuated joints (LF_HFE, LF_KFE, LH_HFE, LH_KFE ...)" in text
    code, data = _new(tmp_path, "car", ROBOTS / "omnicar/urdf/omnicar.urdf.xacro", [])
    assert code == 0 and "kinematics" not in data["wheels"]  # type: ignore[operator]


def test_new_stops_on_stream_loss_without_legs(tmp_path: Path) -> None:
    """A new robot without legs brakes and resumes (ros2_controllers); one on legs keeps
    omni_controller's INACTIVE; one without wheels has no twist to lose."""
    expected = {"omnicar": "stop", "skidsteer": "stop", "kiwi": "stop", "omniquad": "inactive",
                "quadruped": None}
    for robot, want in expected.items():
        code, data = _new(tmp_path, f"{robot}_loss", ROBOTS / robot / "urdf" /
                          f"{robot}.urdf.xacro", EXAMPLES[robot][0])
        assert code == 0, robot
        assert data["command"].get("on_stream_loss") == want, robot  # type: ignore[attr-defined]


def test_new_recognises_omni_wheels_by_their_rollers(tmp_path: Path) -> None:
    """Rollers whose axes lie in the wheel plane (90 deg to the spin axis): omni wheels, at
    any yaw, listed anticlockwise from +x with the layout guess commented per wheel."""
    export = OmniExport(angles=(250.0, 10.0, 300.0, 140.0), rollers=8)  # URDF order != IK's
    omni_export(tmp_path / "cad", export)
    code, data = _new(tmp_path, "omni", tmp_path / "cad" / "urdf" / "omni.urdf", [])
    assert code == 0
    wheels = data["wheels"]
    assert isinstance(wheels, dict) and wheels["drive"] == "omni"
    assert wheels["joints"] == {"WHEEL2": "wheel2_joint", "WHEEL4": "wheel4_joint",
                                "WHEEL1": "wheel1_joint", "WHEEL3": "wheel3_joint"}
    assert wheels["radius"] == export.radius
    text = (tmp_path / "omni" / "robot.yaml").read_text()
    assert "# guess: 4 wheels built of rollers in the wheel plane (omni wheels)" in text
    assert "WHEEL1: \"wheel1_joint\"  # guess: contact at (-0.068, -0.188) m, 250 deg " \
        "anticlockwise from +x" in text
    assert describe(tmp_path / "omni").ok


def test_new_on_plain_omni_wheels_points_to_drive_omni(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    """Without modelled rollers omni wheels look plain: the guess (differential) says why
    it may be wrong, and validation then refuses the layout."""
    urdf = ROBOTS / "kiwi" / "urdf" / "kiwi.urdf.xacro"
    code, data = _new(tmp_path, "kiwi_plain", urdf, [])
    assert code == 1
    wheels = data["wheels"]
    assert isinstance(wheels, dict) and wheels["drive"] == "differential"
    text = (tmp_path / "kiwi_plain" / "robot.yaml").read_text()
    assert "# guess: 3 plain wheels (spin axes not parallel); use --drive omni if they are " \
        "omni wheels without modelled rollers" in text
    assert "not the right position" in capsys.readouterr().err
