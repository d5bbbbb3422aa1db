"""Wheel kinematics: exact numbers for textbook cases, the URDF-derived examples, and the
diagnostics when a description disagrees with its URDF."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from generator.cli.main import main
from generator.kinematics.derive import (
    Parameters,
    WheelRow,
    _jacobian,
    closed_form_fk,
    closed_form_rates,
    symbolic_identity,
)
from generator.pipeline import describe

REPO = Path(__file__).resolve().parents[2]
ROBOTS = REPO / "robots"
MECANUM = (WheelRow("LF", "lf", 1, 1, 1, 1), WheelRow("LH", "lh", 1, -1, 1, -1),
           WheelRow("RF", "rf", 1, 1, -1, -1), WheelRow("RH", "rh", 1, -1, -1, 1))


def _ik(rows: tuple[WheelRow, ...], params: Parameters, drive: str) -> np.ndarray:
    return _jacobian(closed_form_rates(rows, params, drive))


def test_textbook_mecanum_rates() -> None:
    # r = 0.5, lx + ly = 1, rollers at 45 deg (mecanum_angle 135: X pattern), axes aligned
    params = Parameters(0.5, 0.6, 0.4, 135.0, None)
    ik = _ik(MECANUM, params, "mecanum")
    rates = ik @ np.array([10.0, 5.0, 3.0])
    lf, lh, rf, rh = rates
    assert (lf, rf, rh, lh) == pytest.approx((4.0, 36.0, 16.0, 24.0), abs=1e-12)
    assert ik @ np.array([1.5, 0.0, 0.0]) == pytest.approx([3.0] * 4, abs=1e-12)


def test_roller_factor_reduces_to_the_seed_term_at_135_degrees() -> None:
    params = Parameters(0.05, 0.235, 0.188, 135.0, None)
    assert params.kappa == pytest.approx(1.0, abs=1e-15)
    seed = 0.235 - 0.188 / math.tan(math.radians(135.0))  # driveshaft_x - driveshaft_y cot(a)
    assert params.yaw_arm == pytest.approx(seed, abs=1e-15)


def test_textbook_differential_rates() -> None:
    rows = (WheelRow("LEFT", "l", 1, 0, 1, 0), WheelRow("RIGHT", "r", 1, 0, -1, 0))
    params = Parameters(0.1, None, None, None, 0.5)
    ik = _ik(rows, params, "differential")
    assert ik @ np.array([1.0, 0.0, 0.0]) == pytest.approx([10.0, 10.0])
    assert ik @ np.array([0.0, 0.0, 2.0]) == pytest.approx([-5.0, 5.0])


def test_two_wheels_per_side_get_their_side_rate_sign_corrected() -> None:
    rows = (WheelRow("LEFT", "lf", 1, 0, 1, 0), WheelRow("LEFT", "lr", -1, 0, 1, 0),
            WheelRow("RIGHT", "rf", 1, 0, -1, 0), WheelRow("RIGHT", "rr", -1, 0, -1, 0))
    params = Parameters(0.1, None, None, None, 0.5)
    rates = _ik(rows, params, "differential") @ np.array([1.0, 0.0, 2.0])
    assert rates == pytest.approx([5.0, -5.0, 15.0, -15.0])
    fk = closed_form_fk(rows, params, "differential")
    assert fk @ rates == pytest.approx([1.0, 0.0, 2.0])


@pytest.mark.parametrize("drive", ["mecanum", "differential"])
def test_closed_form_is_symbolically_the_physics(drive: str) -> None:
    check = symbolic_identity(drive)
    assert check.ok, check.detail


def test_omnicar_right_wheels_are_negated_and_the_physics_agrees() -> None:
    result = describe(ROBOTS / "omnicar")
    kin = result.kinematics
    assert kin is not None and kin.params is not None
    assert [r.sign for r in kin.rows] == [1, 1, -1, -1]  # RF, RH spin about -y in the URDF
    textbook = _ik(MECANUM, kin.params, "mecanum")
    ik = np.array(kin.ik)
    assert ik[:2] == pytest.approx(textbook[:2], abs=1e-12)
    assert ik[2:] == pytest.approx(-textbook[2:], abs=1e-12)
    assert all(c.ok for c in kin.checks), kin.checks
    notes = [d for d in result.diagnostics if d.path in ("wheels.joints.RF", "wheels.joints.RH")]
    assert [d.message for d in notes] == [
        "joint RF_WHEEL_JNT spins about -y; its IK row is negated (handled automatically)",
        "joint RH_WHEEL_JNT spins about -y; its IK row is negated (handled automatically)"]


def test_omnicar_geometry_comes_from_the_modelled_rollers() -> None:
    kin = describe(ROBOTS / "omnicar").kinematics
    assert kin is not None
    for g in kin.geometry:
        assert g.radius_source == "modelled rollers"
        assert g.radius == pytest.approx(0.05, abs=1e-12)  # 0.038 + 0.012, not the 0.03 hub
        assert g.rollers is not None and g.rollers.count == 8
    axes = {g.wheel.position: g.rollers.contact_axis for g in kin.geometry if g.rollers}
    s = math.sqrt(0.5)
    assert axes["LF"] == pytest.approx((s, -s, 0.0)) and axes["RH"] == pytest.approx((s, -s, 0.0))
    assert axes["LH"] == pytest.approx((s, s, 0.0)) and axes["RF"] == pytest.approx((s, s, 0.0))


def test_omniquad_nominal_posture_moves_the_contact_points(tmp_path: Path) -> None:
    kin = describe(ROBOTS / "omniquad").kinematics
    assert kin is not None and kin.params is not None
    # legs bent (homing qf: HFE 0.5, KFE -1.1 front, mirrored hind): |x| grows from 0.235
    assert kin.params.driveshaft_x == pytest.approx(0.252043386958, abs=1e-9)
    assert kin.params.driveshaft_x != pytest.approx(0.235, abs=1e-3)
    assert kin.params.driveshaft_y == pytest.approx(0.188, abs=1e-12)
    assert all(c.ok for c in kin.checks)
    # the straight-leg posture gives the hip positions back
    straight = tmp_path / "omniquad"
    shutil.copytree(ROBOTS / "omniquad", straight)
    text = (straight / "robot.yaml").read_text()
    posture = "  nominal_posture: {LF_HFE: 0.0, LF_KFE: 0.0, LH_HFE: 0.0, LH_KFE: 0.0, " \
        "RF_HFE: 0.0, RF_KFE: 0.0, RH_HFE: 0.0, RH_KFE: 0.0}\n"
    (straight / "robot.yaml").write_text(text.replace("  mecanum_angle: 135.0\n",
                                                      "  mecanum_angle: 135.0\n" + posture))
    kin0 = describe(straight).kinematics
    assert kin0 is not None and kin0.params is not None
    assert kin0.params.driveshaft_x == pytest.approx(0.235, abs=1e-12)


def test_omniquad_bent_contact_x_matches_the_leg_geometry() -> None:
    kin = describe(ROBOTS / "omniquad").kinematics
    assert kin is not None
    lf = next(g for g in kin.geometry if g.wheel.position == "LF")
    # hip at x = 0.235; thigh 0.2 m at HFE = 0.5, shank 0.2 m at HFE + KFE = -0.6 (about +y:
    # a positive angle moves the foot towards -x... measured from straight down)
    expected = 0.235 - 0.2 * math.sin(0.5) - 0.2 * math.sin(0.5 - 1.1)
    assert lf.contact[0] == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("robot", ["omnicar", "omniquad", "skidsteer"])
def test_fk_times_ik_is_identity_and_round_trip(robot: str) -> None:
    kin = describe(ROBOTS / robot).kinematics
    assert kin is not None
    ik, fk = np.array(kin.ik), np.array(kin.fk)
    target = np.eye(3) if kin.drive == "mecanum" else np.diag([1.0, 0.0, 1.0])
    assert np.max(np.abs(fk @ ik - target)) <= 1e-12
    for v in kin.ik_vectors:
        twist = np.array(v.twist)
        assert np.max(np.abs(fk @ (ik @ twist) - target @ twist)) <= 1e-12
    assert len(kin.ik_vectors) >= 8 and len(kin.fk_vectors) >= 8


def test_driveshaft_disagreeing_with_the_urdf_is_an_error_at_its_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    robot = tmp_path / "omnicar"
    shutil.copytree(ROBOTS / "omnicar", robot)
    text = (robot / "robot.yaml").read_text()
    (robot / "robot.yaml").write_text(text.replace("driveshaft: {x: 0.235, y: 0.188}",
                                                   "driveshaft: {x: 0.235, y: 0.149}"))
    line = next(i for i, t in enumerate((robot / "robot.yaml").read_text().splitlines(), 1)
                if "driveshaft" in t)
    assert main(["kinematics", str(robot), "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    errors = [d for d in report["diagnostics"] if d["severity"] == "error"]
    assert len(errors) == 1
    error = errors[0]
    assert (error["line"], error["column"], error["path"]) == (line, 29, "wheels.driveshaft.y")
    assert error["message"] == (
        "0.149 differs from the URDF contact point y = 0.188 by 39.0 mm; the yaw column of "
        "the IK is 9.2 % off; beyond wheels.geometry_tolerance (1.0 mm): remove the key to use "
        "the URDF value, or fix the URDF")


def test_kinematics_json_has_the_documented_shape(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["kinematics", str(ROBOTS / "omnicar"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["robot"] == "omnicar" and report["drive"] == "mecanum"
    wheel = report["wheels"][0]
    assert {"position", "joint", "center", "contact", "axis", "radius", "sign"} <= set(wheel)
    assert wheel["position"] == "LF" and wheel["sign"] == 1
    assert wheel["contact"] == [0.235, 0.188, -0.08]
    assert report["parameters"] == {"radius": 0.05, "driveshaft_x": 0.235, "driveshaft_y": 0.188,
                                    "mecanum_angle": 135.0, "track_width": None,
                                    "sources": {"driveshaft_x": "description",
                                                "driveshaft_y": "description",
                                                "mecanum_angle": "description",
                                                "radius": "description"}}
    assert report["ik"][0] == [20.0, -20.0, -8.46]
    assert {c["name"] for c in report["checks"]} >= {"closed_form_equals_physical",
                                                      "pinocchio_no_slip",
                                                      "fk_times_ik_is_identity"}
    assert all(c["ok"] for c in report["checks"])


def test_plot_writes_an_svg(tmp_path: Path) -> None:
    out = tmp_path / "layout.svg"
    assert main(["kinematics", str(ROBOTS / "skidsteer"), "--plot", str(out), "-q"]) == 0
    svg = out.read_text()
    assert svg.startswith("<?xml") and "<svg" in svg
    for joint in ("left_front_wheel_joint", "right_rear_wheel_joint"):
        assert joint in svg


def test_a_wrong_track_width_is_an_error(tmp_path: Path) -> None:
    robot = tmp_path / "skidsteer"
    shutil.copytree(ROBOTS / "skidsteer", robot)
    (robot / "robot.yaml").write_text((robot / "robot.yaml").read_text().replace(
        "  twist_limits:", "  track_width: 0.5\n  twist_limits:"))
    result = describe(robot)
    errors = [d for d in result.diagnostics if d.is_error]
    assert [d.path for d in errors] == ["wheels.track_width"]
    assert errors[0].message == (
        "0.5 differs from the URDF track width (left to right contact lines) = 0.35 by 150.0 mm; "
        "the yaw column of the IK is 43 % off; beyond wheels.geometry_tolerance (1.0 mm): remove "
        "the key to use the URDF value, or fix the URDF")


def test_swapped_wheel_positions_are_named(tmp_path: Path) -> None:
    robot = tmp_path / "omnicar"
    shutil.copytree(ROBOTS / "omnicar", robot)
    text = (robot / "robot.yaml").read_text()
    (robot / "robot.yaml").write_text(text.replace(
        "{LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT",
        "{LF: RF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: LF_WHEEL_JNT"))
    result = describe(robot)
    errors = {d.path: d.message for d in result.diagnostics if d.is_error}
    assert set(errors) == {"wheels.joints.LF", "wheels.joints.RF"}
    assert errors["wheels.joints.LF"] == (
        "joint RF_WHEEL_JNT touches the ground at (0.235, -0.188) in base_link, which is not "
        "the front left position LF; assign the joints to the right positions")


@pytest.mark.parametrize("robot", ["omnicar", "omniquad", "kiwi"])
def test_wheels_measured_on_one_shared_evaluator_equal_each_measured_alone(robot: str) -> None:
    # wheel_geometry measures every wheel on one Pinocchio model and Data (reset per wheel);
    # a wheel turned to put its lowest roller down must not move the next one
    from generator.kinematics import wheel_geometry as wg

    r = describe(ROBOTS / robot).robot
    assert r is not None
    shared = wg.wheel_geometry(r)
    alone = [wg.measure_wheel(r.facts, r.urdf.base_link, w, r.nominal_posture,
                              {m.name for m in r.motors}, wg.mesh_files(r))
             for w in r.wheels.wheels]
    assert shared == alone
    ev = wg._Evaluator(r.facts, r.urdf.base_link, r.nominal_posture)
    backwards = [wg.measure_wheel(r.facts, r.urdf.base_link, w, r.nominal_posture,
                                  {m.name for m in r.motors}, wg.mesh_files(r), ev)
                 for w in reversed(r.wheels.wheels)]
    assert backwards[::-1] == alone


def test_slip_probe_reusing_its_data_equals_a_fresh_probe() -> None:
    # SlipProbe keeps one Pinocchio Data for every posture: errors at a posture after other
    # postures are bit for bit those of a probe that saw only that posture
    from generator.kinematics import posture as pk
    from generator.kinematics.wheel_geometry import SlipProbe

    r = describe(ROBOTS / "omniquad").robot
    assert r is not None
    joints = [w.joint for w in r.wheels.wheels]
    postures = pk.random_postures(r, 3, seed=7)
    contacts = [(0.2 * (i + 1), 0.1 * (-1) ** i, -0.3) for i in range(len(joints))]
    directions = [(0.6, 0.8, 0.0)] * len(joints)
    motions = [((0.3, -0.2, 0.5), [1.0 + i for i in range(len(joints))])]
    shared = SlipProbe(r, joints)
    for posture in postures:
        state = shared.at(posture)
        reused = (shared.errors(state, contacts, directions, motions),
                  [f.homogeneous.tolist() for f in shared.wheel_frames(state)])
        fresh = SlipProbe(r, joints)
        state = fresh.at(posture)
        alone = (fresh.errors(state, contacts, directions, motions),
                 [f.homogeneous.tolist() for f in fresh.wheel_frames(state)])
        assert reused == alone


@pytest.mark.parametrize("name", sorted(p.name for p in ROBOTS.iterdir()
                                         if (p / "robot.yaml").exists()))
def test_free_flyer_from_the_fixed_model_is_pinocchios_own(name: str) -> None:
    # The slip probe's free-flyer model is appended to the fixed-base one instead of parsing
    # the URDF again: the same joints, frames and numbers as buildModelFromXML's, in the
    # same order, and the same slip errors bit for bit
    import pinocchio as pin

    from generator.kinematics import posture as pk
    from generator.kinematics.wheel_geometry import SlipProbe, free_flyer
    from generator.source.urdf import pinocchio_model

    r = describe(ROBOTS / name).robot
    assert r is not None
    xml = r.facts.kinematic_xml(r.urdf.base_link)
    fixed = pinocchio_model(xml)
    before = [f.placement.homogeneous.tolist() for f in fixed.frames]
    ours, theirs = free_flyer(fixed), pin.buildModelFromXML(xml, pin.JointModelFreeFlyer())
    assert [f.placement.homogeneous.tolist() for f in fixed.frames] == before  # unchanged
    assert (ours.name, ours.nq, ours.nv, list(ours.names), list(ours.parents)) == \
        (theirs.name, theirs.nq, theirs.nv, list(theirs.names), list(theirs.parents))
    assert [(j.shortname(), j.idx_q, j.idx_v) for j in ours.joints] == \
        [(j.shortname(), j.idx_q, j.idx_v) for j in theirs.joints]
    assert [m.homogeneous.tolist() for m in ours.jointPlacements] == \
        [m.homogeneous.tolist() for m in theirs.jointPlacements]
    assert [(f.name, f.type, f.parentJoint, f.parentFrame, f.placement.homogeneous.tolist())
            for f in ours.frames] == \
        [(f.name, f.type, f.parentJoint, f.parentFrame, f.placement.homogeneous.tolist())
         for f in theirs.frames]
    assert [i.toDynamicParameters().tolist() for i in ours.inertias] == \
        [i.toDynamicParameters().tolist() for i in theirs.inertias]
    joints = [w.joint for w in r.wheels.wheels]
    contacts = [(0.2 * (i + 1), 0.1 * (-1) ** i, -0.3) for i in range(len(joints))]
    motions = [((0.3, -0.2, 0.5), [1.0 + i for i in range(len(joints))])]
    probe = SlipProbe(r, joints)
    parsed = SlipProbe(r, joints)
    parsed.model = theirs
    parsed.base_id = theirs.getFrameId(r.urdf.base_link, pin.FrameType.BODY)
    parsed.ids = [(theirs.getJointId(j), theirs.addFrame(pin.Frame(
        f"{j}_contact", theirs.getJointId(j), pin.SE3.Identity(), pin.FrameType.OP_FRAME)))
        for j in joints]
    parsed.data = theirs.createData()
    for posture in [r.nominal_posture, *pk.random_postures(r, 2, seed=5)]:
        assert probe.errors(probe.at(posture), contacts, [(0.6, 0.8, 0.0)] * len(joints),
                            motions) == \
            parsed.errors(parsed.at(posture), contacts, [(0.6, 0.8, 0.0)] * len(joints),
                          motions)


def test_a_shape_axis_kept_per_rpy_is_the_computed_one_and_follows_the_angles() -> None:
    # wheel_geometry keeps the axis of a shape per rpy (across variants): a hit is the
    # miss's number, another angle another axis, and the kept array cannot be changed
    import pinocchio as pin

    from generator.kinematics.wheel_geometry import _rpy_z

    _rpy_z.cache_clear()
    rpy = (1.5707963267948966, 0.0, 0.25)
    computed = (pin.rpy.rpyToMatrix(*rpy) @ np.array([0.0, 0.0, 1.0])).tolist()
    miss = _rpy_z(rpy)
    hit = _rpy_z(rpy)
    assert _rpy_z.cache_info().hits == 1
    assert miss.tolist() == hit.tolist() == computed
    turned = _rpy_z((1.5707963267948966, 0.0, 0.26))
    assert turned.tolist() == (pin.rpy.rpyToMatrix(1.5707963267948966, 0.0, 0.26)
                               @ np.array([0.0, 0.0, 1.0])).tolist() != computed
    with pytest.raises(ValueError):
        hit[0] = 2.0


def test_cross_is_numpys_bit_for_bit() -> None:
    # wheel_geometry.cross replaces np.cross for the wheel directions: the same numbers,
    # signed zeros included
    import random

    from generator.kinematics.wheel_geometry import cross

    rng = random.Random(3)
    special = (0.0, -0.0, 1.0, -1.0, 1e-300)
    for _ in range(5000):
        a, b = (np.array([rng.choice(special) if rng.random() < 0.25 else rng.uniform(-3, 3)
                          for _ in range(3)]) for _ in range(2))
        assert cross(a, b).tobytes() == np.cross(a, b).tobytes()
    assert cross(np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])).tolist() == [0, 0, 1]


def test_norm_is_numpys_bit_for_bit() -> None:
    # wheel_geometry.norm replaces np.linalg.norm for the wheel vectors: the same numbers
    import random

    from generator.kinematics.wheel_geometry import norm

    rng = random.Random(4)
    special = (0.0, -0.0, 1.0, 1e-150, 1e150)
    for _ in range(5000):
        v = np.array([rng.choice(special) if rng.random() < 0.25 else rng.uniform(-3, 3)
                      for _ in range(3)])
        assert np.float64(norm(v)).tobytes() == np.linalg.norm(v).tobytes()
    assert norm((3.0, 4.0, 0.0)) == 5.0


def test_a_free_flyer_structure_from_the_fixed_models_tells_what_reading_it_tells(
        tmp_path: Path) -> None:
    # the slip probe keys its Data by the fixed-base model's structure and its own sizes
    # (wheel_geometry.free_flyer_structure) instead of reading every joint of the free
    # flyer: two probes' keys are equal exactly when the structures read are, and the
    # structure remembered for a model is the one read, read again once the model grows
    import pinocchio as pin

    from generator.kinematics import wheel_geometry as wg
    from generator.source.urdf import pinocchio_model

    folders = [ROBOTS / name for name in sorted(p.name for p in ROBOTS.iterdir()
                                                if (p / "robot.yaml").exists())]
    folders += [_omnicar_scaled(tmp_path, 0.9), _omnicar_scaled(tmp_path, 1.1)]
    derived, read = [], []
    for folder in folders:
        r = describe(folder).robot
        assert r is not None
        fixed = pinocchio_model(r.facts.kinematic_xml(r.urdf.base_link))
        for extra in range(3):
            model = wg.free_flyer(fixed)
            for i in range(extra):
                model.addFrame(pin.Frame(f"extra_{i}", 1, pin.SE3.Identity(),
                                         pin.FrameType.OP_FRAME))
            derived.append(wg.free_flyer_structure(fixed, model))
            read.append(wg._structure(model))
    assert len(set(read)) == 3 * (len(folders) - 2)  # the scaled omnicars share omnicar's
    assert all((a == b) == (c == d) for a, c in zip(derived, read, strict=True)
               for b, d in zip(derived, read, strict=True))
    r = describe(ROBOTS / "omnicar").robot
    assert r is not None
    model = pin.Model(pinocchio_model(r.facts.kinematic_xml(r.urdf.base_link)))
    miss = wg.structure(model)
    assert wg.structure(model) is miss == wg._structure(model)  # a hit: the key read
    model.addFrame(pin.Frame("grown", 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    grown = wg.structure(model)
    assert grown == wg._structure(model) != miss


def test_dot_each_sums_left_to_right_as_python_floats_bit_for_bit() -> None:
    # derive._dot_each replaces a Python sum per entry for the checks' and the test
    # vectors' matrix products: the same numbers, signed zeros included, and a vector of
    # another length is refused
    import random

    from generator.kinematics.derive import _dot, _dot_each

    def left_to_right(row: list[float], vector: list[float]) -> float:
        total = 0.0
        for a, b in zip(row, vector, strict=True):
            total += a * b
        return total

    rng = random.Random(5)
    special = (0.0, -0.0, 1.0, -1.0, 1e-300, 1e150)
    for shape in ((4, 3), (3, 4), (6, 3), (3, 1), (1, 3)):
        for _ in range(300):
            matrix = np.array([[rng.choice(special) if rng.random() < 0.25 else
                                rng.uniform(-30, 30) for _ in range(shape[1])]
                               for _ in range(shape[0])])
            vectors = [[rng.choice(special) if rng.random() < 0.25 else rng.uniform(-3, 3)
                        for _ in range(shape[1])] for _ in range(rng.randint(1, 5))]
            expected = [[left_to_right(row, v) for row in matrix.tolist()] for v in vectors]
            got = _dot_each(matrix, vectors)
            assert got.tobytes() == np.array(expected).tobytes()
            assert _dot(matrix, vectors[0]) == tuple(expected[0])
    assert _dot_each(np.ones((2, 3)), []).shape == (0, 2)
    with pytest.raises(ValueError):
        _dot_each(np.ones((2, 3)), [(1.0, 2.0)])


def test_dot3_is_numpys_bit_for_bit() -> None:
    # wheel_geometry._dot3 replaces a.dot(b) of two 3-vectors for the roller centres: the
    # same numbers, signed zeros included (numpy adds the products to 0.0 left to right)
    import random

    from generator.kinematics.wheel_geometry import _dot3

    rng = random.Random(8)
    special = (0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 1e150)
    for _ in range(20000):
        a, b = ([rng.choice(special) if rng.random() < 0.3 else rng.uniform(-3, 3)
                 for _ in range(3)] for _ in range(2))
        assert np.float64(_dot3(a, b)).tobytes() == np.array(a).dot(np.array(b)).tobytes()
    assert np.float64(_dot3((-0.0, 0.0, -0.0), (1.0, -1.0, 1.0))).tobytes() == \
        np.float64(0.0).tobytes()


def test_mean_is_numpys_bit_for_bit() -> None:
    # wheel_geometry._np_mean replaces np.mean for the roller centres along the axis: the same
    # numbers, for the lengths of roller rings and beyond numpy's pairwise blocks
    import random

    from generator.kinematics.wheel_geometry import _np_mean as mean

    rng = random.Random(9)
    for n in [*range(1, 40), 127, 128, 129, 300]:
        for _ in range(50):
            values = [rng.uniform(-3, 3) * 10 ** rng.randint(-8, 8) for _ in range(n)]
            assert np.float64(mean(values)).tobytes() == np.float64(np.mean(values)).tobytes()


def test_random_twists_kept_per_limits_are_the_drawn_ones() -> None:
    # derive keeps the checks' random twists by the limits, count, seed and fallback: a hit
    # is what drawing them gives, another limit other twists
    import random

    from generator.kinematics.derive import _twist_samples

    def drawn(x: float, y: float, z: float, n: int, seed: int) -> list[tuple[float, ...]]:
        rng = random.Random(seed)
        return [(rng.uniform(-x, x), rng.uniform(-y, y), rng.uniform(-z, z)) for _ in range(n)]

    _twist_samples.cache_clear()
    miss = _twist_samples(1.5, 0.0, 2.0, 20, 1, 1.0)
    hit = _twist_samples(1.5, 0.0, 2.0, 20, 1, 1.0)
    assert _twist_samples.cache_info().hits == 1
    assert list(miss) == list(hit) == drawn(1.5, 1.0, 2.0, 20, 1)  # y disabled: within 1
    assert list(_twist_samples(1.6, 0.0, 2.0, 20, 1, 1.0)) == drawn(1.6, 1.0, 2.0, 20, 1) \
        != list(miss)


def test_worst_is_the_entry_farthest_beyond_its_bound() -> None:
    from generator.kinematics.derive import _worst

    errors = np.array([[0.1, -0.4], [0.3, 0.0]])
    bounds = np.array([[1.0, 0.5], [0.2, 0.1]])
    assert _worst(errors, bounds) == (False, 0.3, 0.2)  # 1.5 of its bound
    assert _worst(errors, bounds * 10) == (True, 0.3, 2.0)
    assert _worst(np.zeros((0, 3)), np.zeros((0, 3))) == (True, 0.0, 0.0)


def test_dot_of_two_vectors_is_matmuls_bit_for_bit() -> None:
    # wheel_geometry and the slip bounds take a.dot(b) for a @ b of two 1-d arrays: the
    # same numbers, signed zeros included, for 3-vectors and the probe's velocity rows
    import random

    rng = random.Random(6)
    special = (0.0, -0.0, 1.0, -1.0, 1e-300, 1e150)
    for n in (3, 3, 3, 12, 42):
        for _ in range(2000):
            a, b = (np.array([rng.choice(special) if rng.random() < 0.25 else
                              rng.uniform(-3, 3) for _ in range(n)]) for _ in range(2))
            assert np.float64(a.dot(b)).tobytes() == np.float64(a @ b).tobytes()


def _omnicar_scaled(tmp_path: Path, scale: float) -> Path:
    """omnicar with its wheels moved (the URDF's wheel_x, wheel_y and the declared driveshaft
    scaled alike): a model of the same structure with other numbers."""
    import re

    folder = tmp_path / f"omnicar_{scale:g}"
    shutil.copytree(ROBOTS / "omnicar", folder)
    xacro = folder / "urdf" / "omnicar.urdf.xacro"
    text = xacro.read_text()
    x, y = (float(re.search(rf'name="wheel_{a}" value="([0-9.]+)"', text).group(1)) * scale
            for a in ("x", "y"))
    for a, v in (("x", x), ("y", y)):
        text = re.sub(rf'name="wheel_{a}" value="[0-9.]+"', f'name="wheel_{a}" value="{v}"', text)
    xacro.write_text(text)
    desc = folder / "robot.yaml"
    desc.write_text(re.sub(r"driveshaft: \{[^}]*\}", f"driveshaft: {{x: {x}, y: {y}}}",
                           desc.read_text()))
    return folder


def test_pinocchio_data_kept_between_robots_gives_what_a_new_one_gives(tmp_path: Path) -> None:
    # wheel_geometry and the slip probe take a Data made for an earlier model of the same
    # structure (wheel_geometry.take_data): a hit gives the miss's results bit for bit, and
    # the other numbers of the model are its own
    from generator.kinematics import wheel_geometry as wg

    first, second = _omnicar_scaled(tmp_path, 0.9), _omnicar_scaled(tmp_path, 1.1)
    wg._free_data.clear()
    alone = describe(second).kinematics  # a miss: no Data of this structure kept
    assert alone is not None and len(wg._free_data) == 2  # the fixed and the free-flyer one
    kept = wg._free_data.values()
    wg._free_data.clear()
    before = describe(first).kinematics
    assert before is not None
    reused = list(wg._free_data.values())
    after = describe(second).kinematics  # hits: the Data first's models left
    assert after is not None
    assert [id(d) for d in wg._free_data.values()] == [id(d) for d in reused]
    assert all(id(d) not in map(id, kept) for d in reused)
    assert after.geometry == alone.geometry and after.checks == alone.checks
    assert after.ik == alone.ik and after.physical_ik == alone.physical_ik
    # a changed number changes the output
    assert before.geometry != after.geometry and before.ik != after.ik
    assert before.geometry[0].contact[0] == pytest.approx(0.9 / 1.1 * after.geometry[0].contact[0])


def test_a_data_goes_only_to_a_model_of_its_structure() -> None:
    from generator.kinematics import wheel_geometry as wg
    from generator.source.urdf import pinocchio_model

    wg._free_data.clear()
    models = []
    for name in ("omnicar", "omniquad"):
        r = describe(ROBOTS / name).robot
        assert r is not None
        models.append(pinocchio_model(r.facts.kinematic_xml(r.urdf.base_link)))
    data, key = wg.take_data(models[0])
    wg.give_data(key, data)
    other, other_key = wg.take_data(models[1])  # another structure: a Data of its own
    assert other is not data and other_key != key and models[1].check(other)
    again, _ = wg.take_data(models[0])
    assert again is data
    again_too, _ = wg.take_data(models[0])  # taken: not handed out twice
    assert again_too is not data
