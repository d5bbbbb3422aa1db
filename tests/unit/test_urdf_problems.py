"""Issue 19's cases: bad URDF/xacro input is refused with a location in the URDF (or the
xacro source line), never a traceback, never accepted when the model is invalid."""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pytest

from generator.base.diagnostics import display_path
from generator.pipeline import describe

ROOT = Path(__file__).resolve().parents[2]


def mutant(tmp: Path, robot: str, old: str, new: str, count: int = -1) -> Path:
    shutil.copytree(ROOT / "robots" / robot, tmp / robot)
    xacro = tmp / robot / "urdf" / f"{robot}.urdf.xacro"
    text = xacro.read_text(encoding="utf-8")
    assert old in text
    xacro.write_text(text.replace(old, new, count), encoding="utf-8")
    return tmp / robot


def errors(robot_dir: Path) -> list[str]:
    result = describe(robot_dir)
    return [d.format(robot_dir) for d in result.diagnostics if d.is_error]


@pytest.fixture(autouse=True)
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MULINEX_GEN_CACHE", str(tmp_path / "cache"))


SKID_MASS = '<mass value="${base_mass}"/>'


@pytest.mark.parametrize(("value", "message"), [
    ("nan", "nan is not a finite number"),
    ("-inf", "-inf is not a finite number"),
    ("1 2", "'1 2' has 2 numbers, expected 1"),
    ("\u0661", "'\u0661' is not a number"),
    ("-1", "-1 is not a valid mass; it must be >= 0"),
])
def test_bad_mass_is_located_at_the_attribute(tmp_path: Path, value: str, message: str) -> None:
    robot = mutant(tmp_path, "skidsteer", SKID_MASS, f'<mass value="{value}"/>')
    assert errors(robot) == [f"urdf/skidsteer.urdf.xacro:57:13: link[base_link].inertial.mass."
                             f"value: {message}" + errors(robot)[0].split(message, 1)[1]]
    assert "(line 25 of the xacro expansion " in errors(robot)[0]


def test_nan_wheel_radius_property_points_at_its_definition(tmp_path: Path) -> None:
    robot = mutant(tmp_path, "skidsteer", 'name="wheel_radius" value="0.05"',
                   'name="wheel_radius" value="nan"')
    found = errors(robot)
    assert found and all(e.startswith("urdf/skidsteer.urdf.xacro:20:39: ") for e in found)
    assert any("link[left_front_wheel].collision.geometry.cylinder.radius: nan is not a finite "
               "number" in e for e in found)


def test_negative_length_and_inertia(tmp_path: Path) -> None:
    robot = mutant(tmp_path, "skidsteer", 'ixx="', 'ixx="-', 1)
    assert [e.split(" is a")[0] for e in errors(robot)] == [
        "urdf/skidsteer.urdf.xacro:45:3: link[base_link].inertial.inertia.ixx: -0.087"]
    # off-diagonal terms that break the triangle inequality
    odd = mutant(tmp_path / "c", "skidsteer", 'ixy="0.0" ixz="0.0"', 'ixy="5.0" ixz="0.0"', 1)
    assert [e.split(" (")[0] for e in errors(odd)] == [
        "urdf/skidsteer.urdf.xacro:45:3: link[base_link].inertial.inertia: the inertia "
        "matrix is not positive semi-definite"]
    robot = mutant(tmp_path / "b", "skidsteer", 'name="wheel_width" value="0.04"',
                   'name="wheel_width" value="-0.04"')
    assert "cylinder.length: -0.04 is not a valid length; it must be > 0" in errors(robot)[0]


def test_wheel_far_away_and_huge_radius_are_refused(tmp_path: Path) -> None:
    far = mutant(tmp_path, "skidsteer", 'name="wheel_x" value="0.235"',
                 'name="wheel_x" value="1e308"')
    assert "origin.xyz: 1e+308 m is farther than 1000 m from the parent frame" in errors(far)[0]
    huge = mutant(tmp_path / "b", "skidsteer", 'name="wheel_radius" value="0.05"',
                  'name="wheel_radius" value="1e6"')
    found = errors(huge)
    assert len(found) == 4
    assert "joint[left_front_wheel_joint]: wheel joint left_front_wheel_joint: its radius " \
        "1e+06 m (cylinder collision) cannot be a wheel's" in found[0]


def test_revolute_wheel_that_cannot_turn(tmp_path: Path) -> None:
    robot = mutant(tmp_path, "skidsteer", 'type="continuous">',
                   'type="revolute"><limit effort="1" velocity="1"/>')
    found = errors(robot)
    assert len(found) == 4
    assert "is revolute with lower 0 and upper 0 (omitted limits are 0), so it cannot turn " \
        "at all; a driven wheel turns without end" in found[0]


def test_revolute_wheel_with_a_huge_range_is_refused(tmp_path: Path) -> None:
    robot = mutant(tmp_path, "skidsteer", 'type="continuous">',
                   'type="revolute"><limit lower="-1e6" upper="1e6" effort="1" velocity="1"/>', 1)
    found = [e for e in errors(robot) if "revolute" in e]  # the four wheels of the macro
    assert len(found) == 4
    assert found[0] == (
        "robot.yaml:22:12: wheels.joints.LEFT[0]: wheel joint 'left_front_wheel_joint' is "
        "revolute with limits [-1e+06, 1e+06] rad, so it turns at most 2e+06 rad (3.18e+05 "
        "turns) before its limits stop it (ros2_control's joint limiter reads them from the "
        "URDF, simulators enforce them); a driven wheel turns without end and a URDF revolute "
        "joint is always bounded: make it type=\"continuous\" in the URDF (its <limit effort "
        "velocity> stays, lower/upper go)")


def test_renamed_root_link_is_located_at_the_link(tmp_path: Path) -> None:
    robot = mutant(tmp_path, "skidsteer", 'link name="base_link"', 'link name="base"')
    text = (robot / "urdf" / "skidsteer.urdf.xacro").read_text()
    footprint = re.compile(r"  <!-- A root without inertia.*?</joint>\n", re.S)  # base is root
    (robot / "urdf" / "skidsteer.urdf.xacro").write_text(
        footprint.sub("", text).replace('link="base_link"', 'link="base"'))
    assert [e.split(" (line")[0] for e in errors(robot)] == [
        "urdf/skidsteer.urdf.xacro:45:3: link[base]: the root link is 'base', not 'base_link' "
        "(the default of urdf.base_link); rename it, or set urdf.base_link: base in the "
        "description"]


def test_urdfdom_refusal_is_a_located_error(tmp_path: Path) -> None:
    robot = mutant(tmp_path, "skidsteer", 'type="continuous">', 'type="revolute">', 1)
    xacro = robot / "urdf" / "skidsteer.urdf.xacro"
    xacro.write_text(xacro.read_text().replace(
        '<limit effort="${wheel_effort}" velocity="${wheel_velocity}"/>', ""))
    found = errors(robot)  # urdfdom stops at the first joint it refuses
    assert len(found) == 1
    assert ": joint[left_front_wheel_joint]: urdfdom cannot read it (Joint " \
        "[left_front_wheel_joint] is of type REVOLUTE but it does not specify limits" in found[0]
    kept = Path(found[0].split(":")[0])
    assert kept.suffix == ".urdf" and "cache" in kept.parts  # the kept expansion


@pytest.mark.parametrize("case", ["directory", "loop", "fifo"])
def test_file_system_cases(tmp_path: Path, case: str) -> None:
    robot = tmp_path / "skidsteer"
    shutil.copytree(ROOT / "robots" / "skidsteer", robot)
    target = robot / "urdf" / "skidsteer.urdf.xacro"
    target.unlink()
    if case == "directory":
        target.mkdir()
    elif case == "loop":
        target.symlink_to(target)
    else:
        os.mkfifo(target)
    want = {"directory": "is a directory", "loop": "is a symbolic link loop",
            "fifo": "is not a regular file (a FIFO, socket or device)"}[case]
    found = errors(robot)
    assert len(found) == 1 and want in found[0] and "urdf.file: cannot load" in found[0]
    assert display_path(target, robot) in found[0]
