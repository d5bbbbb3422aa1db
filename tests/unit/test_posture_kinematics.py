"""Wheel kinematics that follow the legs: the symbolic chains against Pinocchio, J(q) of the
omniquad at its postures (exact numbers), the proof catching wrong models, the conditioning
guard on wheels that can be put in a line, the re-evaluation threshold, and the CLI."""

from __future__ import annotations

import dataclasses
import json
import math
import random
import shutil
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from generator.cli.main import main
from generator.kinematics.chains import ChainBuilder, ChainError
from generator.kinematics.posture import (
    PostureModel,
    _threshold,
    prove,
    random_postures,
)
from generator.kinematics.wheel_geometry import set_joint
from generator.pipeline import describe
from generator.source.urdf import pinocchio_model

REPO = Path(__file__).resolve().parents[2]
ROBOTS = REPO / "robots"
SLIDING = REPO / "tests" / "invalid" / "urdf" / "sliding_wheels.urdf"

CHAIN_URDF = """<?xml version="1.0"?>
<robot name="chain">
  <link name="world_root"/>
  <link name="base_link"/>
  <link name="a"/><link name="b"/><link name="c"/><link name="wheel"/>
  <joint name="MOUNT" type="fixed"><parent link="world_root"/><child link="base_link"/>
    <origin xyz="0.05 -0.02 0.3" rpy="0.02 -0.03 0.4"/></joint>
  <joint name="TILT" type="revolute"><parent link="base_link"/><child link="a"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="SLIDE" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="TURN" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="0.02 0 -0.1" rpy="0 0 0.5"/><axis xyz="0 0 1"/></joint>
  <joint name="WHEEL" type="continuous"><parent link="c"/><child link="wheel"/>
    <origin xyz="0 0.03 -0.05" rpy="0 0 0"/><axis xyz="0 1 0"/></joint>
</robot>
"""


@pytest.mark.parametrize("mount", ["fixed", "floating", "sibling"])
def test_chain_placements_equal_pinocchio_for_unaligned_prismatic_and_continuous_joints(
        mount: str) -> None:
    import pinocchio as pin

    if mount == "sibling":  # base_link on a joint of its own; the leg hangs from the root
        urdf = CHAIN_URDF.replace('name="MOUNT" type="fixed"', 'name="MOUNT" type="revolute"') \
            .replace('<origin xyz="0.05 -0.02 0.3" rpy="0.02 -0.03 0.4"/></joint>',
                     '<origin xyz="0.05 -0.02 0.3" rpy="0.02 -0.03 0.4"/><axis xyz="0 0 1"/>'
                     '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>') \
            .replace('<parent link="base_link"/><child link="a"/>',
                     '<parent link="world_root"/><child link="a"/>')
    else:
        urdf = CHAIN_URDF.replace('name="MOUNT" type="fixed"', f'name="MOUNT" type="{mount}"')
    names = ("TILT", "SLIDE", "TURN")
    q = ca.SX.sym("q", 3)
    builder = ChainBuilder(urdf, "base_link", {}, {n: q[i] for i, n in enumerate(names)})
    expected_chain = ["TILT", "SLIDE", "TURN"]
    assert builder.chain_joints("WHEEL") == expected_chain
    pose = builder.joint_frame("WHEEL")
    f = ca.Function("f", [q], [pose.rotation, pose.translation])
    model = pinocchio_model(urdf)
    data = model.createData()
    base = model.getFrameId("base_link", pin.FrameType.BODY)
    rng = random.Random(4)
    worst = 0.0
    for _ in range(50):
        values = [rng.uniform(-1, 1), rng.uniform(-0.1, 0.1), rng.uniform(-3, 3)]
        config = pin.neutral(model)
        for name, value in zip(names, values, strict=True):
            set_joint(model, config, name, value)
        pin.forwardKinematics(model, data, config)
        pin.updateFramePlacements(model, data)
        expected = data.oMf[base].actInv(data.oMi[model.getJointId("WHEEL")])
        rot, trans = (np.asarray(v, dtype=float) for v in f(values))
        worst = max(worst, float(np.max(np.abs(rot - expected.rotation))),
                    float(np.max(np.abs(trans.ravel() - expected.translation))))
    assert worst < 1e-12


def test_a_joint_without_one_axis_is_refused() -> None:
    planar = CHAIN_URDF.replace('type="prismatic"', 'type="planar"')
    q = ca.SX.sym("q", 1)
    builder = ChainBuilder(planar, "base_link", {}, {"TILT": q[0]})
    with pytest.raises(ChainError, match="SLIDE has 3 degrees of freedom"):
        builder.joint_frame("WHEEL")


@pytest.fixture(scope="module")
def omniquad() -> tuple[object, PostureModel]:
    result = describe(ROBOTS / "omniquad")
    assert result.ok and result.kinematics is not None
    model = result.kinematics.posture
    assert model is not None
    return result, model


def _final(result: object, name: str) -> dict[str, float]:
    robot = result.robot  # type: ignore[attr-defined]
    posture = next(p for p in robot.postures if p.name == name)
    return dict(posture.final(robot.joints, robot.nominal_posture))


def test_omniquad_geometry_at_rest_and_stand(omniquad: tuple[object, PostureModel]) -> None:
    result, model = omniquad
    rest = model.evaluate(_final(result, "rest"))
    stand = model.evaluate(_final(result, "stand"))
    assert rest.arms() == pytest.approx((0.235, 0.188), abs=1e-12)
    assert stand.arms() == pytest.approx((0.252043386958, 0.188), abs=1e-11)
    # rest: lx + ly = 0.423, r = 0.05 -> yaw column 8.46; the left axes point along -y
    expected = np.array([[-20, 20, 8.46], [-20, -20, 8.46], [20, 20, 8.46], [20, -20, 8.46]])
    assert np.max(np.abs(rest.ik - expected)) < 1e-9
    assert np.max(np.abs(stand.ik[:, 2] - (0.252043386958 + 0.188) / 0.05)) < 1e-9
    # measured in the nominal (stand) column lengths: the yaw column is 8.46 / 8.80087 of it
    assert rest.conditioning == pytest.approx((0.423 / (0.252043386958 + 0.188)) ** 2, abs=1e-9)
    assert stand.conditioning == pytest.approx(1.0, abs=1e-12)
    assert np.max(np.abs(rest.fk @ rest.ik - np.eye(3))) < 1e-12
    assert rest.contacts[2] == pytest.approx([-0.45] * 4, abs=1e-12)  # the wheel bottoms


def test_omniquad_posture_checks_pass_at_over_100_postures(
        omniquad: tuple[object, PostureModel]) -> None:
    result, _ = omniquad
    kin = result.kinematics  # type: ignore[attr-defined]
    checks = {c.name: c for c in kin.checks if c.name.startswith("posture_")}
    assert set(checks) == {"posture_nominal_equals_urdf_physics",
                           "posture_nominal_equals_closed_form",
                           "posture_contacts_equal_pinocchio", "posture_no_slip_pinocchio",
                           "posture_fk_times_ik_is_identity"}
    assert all(c.ok for c in checks.values())
    assert kin.proof.postures >= 100 and kin.proof.skipped == 0
    assert max(kin.proof.contact_error, kin.proof.slip_error, kin.proof.fk_error) <= 1e-9


def test_random_postures_stay_within_the_urdf_limits(omniquad: tuple[object, PostureModel]) \
        -> None:
    result, _ = omniquad
    robot = result.robot  # type: ignore[attr-defined]
    for posture in random_postures(robot, 200, 9):
        for name, value in posture.items():
            lim = robot.facts.joints[name].limits
            assert lim.lower <= value <= lim.upper


@pytest.mark.parametrize("mutation", ["contacts", "ik", "roller"])
def test_the_proof_catches_a_wrong_model(omniquad: tuple[object, PostureModel],
                                         mutation: str) -> None:
    result, model = omniquad
    robot = result.robot  # type: ignore[attr-defined]
    if mutation == "contacts":  # contact points 1 mm off along x
        wrong = dataclasses.replace(model, contacts=model.contacts + ca.SX(
            np.array([[1e-3] * 4, [0.0] * 4, [0.0] * 4])))
    elif mutation == "ik":  # the yaw column of one wheel 1 % too large
        ik = ca.SX(model.ik)
        ik[0, 2] = ik[0, 2] * 1.01
        wrong = dataclasses.replace(model, ik=ik)
    else:  # the IK of a wheel whose rollers lean the other way
        ik = ca.SX(model.ik)
        ik[0, 1] = -ik[0, 1]
        wrong = dataclasses.replace(model, ik=ik)
    proof = prove(robot, wrong, random_postures(robot, 5, 1))
    assert max(proof.contact_error, proof.slip_error) > 1e-4


def _sliding(tmp_path: Path, postures: str = "") -> Path:
    shutil.copy(SLIDING, tmp_path / "sliding_wheels.urdf")
    (tmp_path / "robot.yaml").write_text(
        "schema_version: 1\nname: sliding_wheels\nurdf: {file: sliding_wheels.urdf}\n"
        "wheels:\n  drive: differential\n  joints: {LEFT: [LEFT_WHEEL_JNT], RIGHT: "
        "[RIGHT_WHEEL_JNT]}\n  kinematics: posture\n  twist_limits: {x: 0.5, y: 0.0, z: 1.0}\n"
        "joints: [LEFT_SLIDE, RIGHT_SLIDE]\nhardware: {profile: mock}\n" + postures,
        encoding="utf-8")
    return tmp_path


def test_wheels_slid_into_a_line_are_ill_conditioned(tmp_path: Path) -> None:
    result = describe(_sliding(tmp_path))
    assert result.ok, [str(d) for d in result.diagnostics]
    model = result.kinematics.posture  # type: ignore[union-attr]
    assert model is not None
    wide = model.evaluate({"LEFT_SLIDE": 0.1, "RIGHT_SLIDE": 0.1})
    assert wide.arms()[1] == pytest.approx(0.3, abs=1e-12)  # track 0.6
    # differential: rate = (vx -/+ (t/2) wz) / r, r = 0.1 (the rows' signs from the axes)
    assert np.abs(wide.ik) == pytest.approx(np.array([[10, 0, 3], [10, 0, 3]]), abs=1e-9)
    assert not model.ill_conditioned(wide.conditioning)
    # measured in the nominal column lengths (track 0.4): the yaw column grows with the track
    assert wide.conditioning == pytest.approx((0.6 / 0.4) ** 2, abs=1e-12)
    closer = model.evaluate({"LEFT_SLIDE": -0.15, "RIGHT_SLIDE": -0.15})  # track 0.1
    assert closer.conditioning == pytest.approx((0.1 / 0.4) ** 2, abs=1e-12)  # 0.0625
    assert not model.ill_conditioned(closer.conditioning)  # a weaker yaw arm, still exact
    narrow = model.evaluate({"LEFT_SLIDE": -0.185, "RIGHT_SLIDE": -0.185})  # track 0.03
    assert narrow.conditioning == pytest.approx((0.03 / 0.4) ** 2, abs=1e-12)  # 0.0056
    assert model.ill_conditioned(narrow.conditioning)  # the yaw arm below 10 % of nominal
    line = model.evaluate({"LEFT_SLIDE": -0.2, "RIGHT_SLIDE": -0.2})
    assert line.conditioning == 0.0 and model.ill_conditioned(line.conditioning)
    # both wheels on the left of the base (y = 0 and -0.3 are the right one's): rows (10, 0)
    # and (10, 3) -> det = 200 * 9 - 30^2 = 900 over the nominal 200 * 8 = 1600
    skewed = model.evaluate({"LEFT_SLIDE": -0.2, "RIGHT_SLIDE": 0.1})
    assert skewed.conditioning == pytest.approx(900 / 1600, abs=1e-12)


def test_the_threshold_follows_the_measured_sensitivity(
        omniquad: tuple[object, PostureModel]) -> None:
    _, model = omniquad
    assert model.sensitivity == pytest.approx(0.598, abs=0.01)
    assert model.threshold == 0.001  # 1e-3 / 0.598 = 1.67e-3, rounded down to 1-2-5
    assert (_threshold(0.3), _threshold(0.15), _threshold(2.0), _threshold(0.0)) == \
        (0.002, 0.005, 0.0005, 0.001)


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_kinematics_at_named_and_given_postures_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "kinematics", str(ROBOTS / "omniquad"), "--json",
                       "--posture", "rest", "--posture", "stand", "LF_HFE=1.2", "LF_KFE=-2.0")
    assert code == 0
    postures = json.loads(out)["postures"]
    assert [p["label"] for p in postures] == ["rest", "stand LF_HFE=1.2 LF_KFE=-2.0"]
    assert (postures[0]["lx"], postures[0]["ly"]) == (0.235, 0.188)
    assert postures[1]["joints"]["LF_HFE"] == 1.2 and postures[1]["joints"]["LH_HFE"] == -0.5
    lf = postures[1]["contacts"][0]
    assert lf[0] < 0.2 and postures[1]["contact_plane_tilt_deg"] > 1.0  # the LF leg folded
    assert postures[1]["ill_conditioned"] is False


def test_kinematics_posture_text_and_side_by_side_plot(capsys: pytest.CaptureFixture[str],
                                                        tmp_path: Path) -> None:
    svg = tmp_path / "layout.svg"
    code, out, _ = run(capsys, "kinematics", str(ROBOTS / "omniquad"), "--posture", "rest",
                       "--posture", "stand", "--plot", str(svg))
    assert code == 0
    assert "at posture rest:" in out and "lx 0.235  ly 0.188" in out
    assert "at posture stand:" in out and "lx 0.252043" in out
    text = svg.read_text(encoding="utf-8")
    assert "wheel contacts at 2 postures" in text
    assert text.count("conditioning 0.924038<") == 1 and text.count("conditioning 1<") == 1


def test_kinematics_posture_usage_errors(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "kinematics", str(ROBOTS / "omniquad"), "--posture", "LF_HPE=1")
    assert code == 2 and "no joint 'LF_HPE'; did you mean LF_HFE?" in err
    code, _, err = run(capsys, "kinematics", str(ROBOTS / "omniquad"), "--posture", "sit")
    assert code == 2 and "no posture 'sit'" in err
    code, _, err = run(capsys, "kinematics", str(ROBOTS / "omniquad"), "--posture", "LF_HFE=x")
    assert code == 2 and "'x' is not a number" in err
    code, _, err = run(capsys, "kinematics", str(ROBOTS / "skidsteer"), "--posture", "a=1")
    assert code == 2 and "has no joints" in err


def test_a_fixed_mode_robot_is_told_how_far_its_geometry_is(
        capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    folder = tmp_path / "omniquad"
    shutil.copytree(ROBOTS / "omniquad", folder)
    yaml = folder / "robot.yaml"
    yaml.write_text(yaml.read_text(encoding="utf-8").replace("kinematics: posture",
                                                             "kinematics: fixed"),
                    encoding="utf-8")
    code, out, _ = run(capsys, "kinematics", str(folder), "--posture", "rest")
    assert code == 0
    # fixed at the stand posture's lx 0.2520 + ly 0.188 vs rest's 0.235 + 0.188
    off = 100 * (0.252043386958 - 0.235) / 0.423
    assert f"its constant yaw column is {off:.1f} % off at this posture" in out
    assert math.isclose(off, 4.03, abs_tol=0.01)


def test_the_kinematics_report_summarises_the_postures(capsys: pytest.CaptureFixture[str]) \
        -> None:
    code, out, _ = run(capsys, "kinematics", str(ROBOTS / "omniquad"))
    assert code == 0
    assert "posture kinematics (wheels.kinematics: posture): J(q) follows LF_HFE, LF_KFE" in out
    assert "re-evaluated when a joint moved > 0.001" in out
    rest = next(line for line in out.splitlines() if line.strip().startswith("rest "))
    assert rest.split() == ["rest", "0.235", "0.188", "0.924038"]
    code, out, _ = run(capsys, "kinematics", str(ROBOTS / "omniquad"), "--json")
    summary = json.loads(out)["posture_kinematics"]
    assert summary["threshold"] == 0.001 and summary["conditioning_guard"] == 0.01
    assert [p["label"] for p in summary["postures"]] == ["nominal", "rest", "stand", "homing"]
    assert summary["postures"][1]["lx"] == 0.235
    code, out, _ = run(capsys, "kinematics", str(ROBOTS / "omnicar"))
    assert code == 0 and "posture kinematics" not in out
