"""A large URDF costs linear time: payload links stay out of Pinocchio's model (whose build is
quadratic in the frames) and urdfdom reads them in chunks, still reporting what it refuses."""

from __future__ import annotations

import importlib.util
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from generator.pipeline import describe
from generator.source import urdf, urdf_canonical, urdf_prune
from generator.source.load import expand_urdf
from generator.source.urdf import UrdfFacts, UrdfParseError, parse_urdf, pinocchio_model

ROOT = Path(__file__).resolve().parents[2]
_SPEC = importlib.util.spec_from_file_location("large_urdf", ROOT / "benchmarks" / "large_urdf.py")
assert _SPEC is not None and _SPEC.loader is not None
large_urdf = importlib.util.module_from_spec(_SPEC)  # the benchmark's large URDF generator
_SPEC.loader.exec_module(large_urdf)

WHEEL = """<link name="wheel"><collision><geometry><cylinder radius="0.05" length="0.04"/>
</geometry></collision></link>
<joint name="wheel_joint" type="continuous"><parent link="base_link"/><child link="wheel"/>
<axis xyz="0 1 0"/></joint>
<link name="hub_cap"/>
<joint name="hub_cap_joint" type="fixed"><parent link="wheel"/><child link="hub_cap"/></joint>
"""


def payload(i: int, parent: str, mass: str = '<mass value="0.1"/>') -> str:
    return (f'<link name="p{i}"><inertial>{mass}<inertia ixx="1" ixy="0" ixz="0" iyy="1" '
            f'iyz="0" izz="1"/></inertial></link><joint name="p{i}_joint" type="fixed">'
            f'<parent link="{parent}"/><child link="p{i}"/></joint>\n')


def robot(n: int, bad: int | None = None) -> str:
    links = "".join(payload(i, "base_link" if i % 3 == 0 else f"p{i - 1}",
                            "<mass/>" if i == bad else '<mass value="0.1"/>')
                    for i in range(n))
    return f'<robot name="r"><link name="base_link"/>{WHEEL}{links}</robot>'


def test_payload_links_are_left_out_of_the_kinematic_model() -> None:
    facts = parse_urdf(robot(5))
    assert facts.pruned == frozenset({"p0", "p1", "p2", "p3", "p4"})
    kept = ET.fromstring(facts.kinematic_xml("base_link"))
    assert [e.get("name") for e in kept] == ["base_link", "wheel", "wheel_joint", "hub_cap",
                                             "hub_cap_joint"]
    assert set(facts.links) == {"base_link", "wheel", "hub_cap", "p0", "p1", "p2", "p3", "p4"}


def test_a_kept_link_keeps_its_path_to_the_root() -> None:
    facts = parse_urdf(robot(5))
    kept = ET.fromstring(facts.kinematic_xml("p4"))
    assert [e.get("name") for e in kept if e.tag == "link"] == ["base_link", "wheel", "hub_cap",
                                                                "p3", "p4"]


def test_a_malformed_tree_is_not_pruned() -> None:
    text = robot(3).replace('<link name="p2">', '<link name="p1">')  # a duplicate name
    assert urdf_prune.left_out(ET.fromstring(text)) == frozenset()


@pytest.mark.parametrize("chunk", [2, 500])
def test_urdfdom_refusal_in_a_left_out_link_is_located(monkeypatch: pytest.MonkeyPatch,
                                                        chunk: int) -> None:
    monkeypatch.setattr(urdf_prune, "CHUNK", chunk)
    with pytest.raises(UrdfParseError) as caught:
        parse_urdf(robot(7, bad=4))
    [problem] = caught.value.problems
    assert problem.path == "link[p4].inertial"
    assert "urdfdom cannot read it" in problem.message
    assert "Could not parse inertial element for Link [p4]" in problem.message


def _validate_s(tmp: Path, links: int) -> float:
    description = large_urdf.write_robot(tmp, links * large_urdf.PAYLOAD_BYTES / 1e6)
    start = time.perf_counter()
    result = describe(description)
    elapsed = time.perf_counter() - start
    assert result.ok
    return elapsed


def test_validate_time_grows_linearly(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MULINEX_GEN_CACHE", str(tmp_path / "cache"))
    (tmp_path / "small").mkdir()
    (tmp_path / "large").mkdir()
    _validate_s(tmp_path / "small", 50)  # warm: imports, first-use costs
    small = min(_validate_s(tmp_path / "small", 500) for _ in range(2))
    large = _validate_s(tmp_path / "large", 2000)
    # 4x the links: linear is 4x, the quadratic Pinocchio build was about 16x.
    assert large / small < 8.0


@pytest.mark.parametrize("robot_dir", sorted((ROOT / "robots").glob("*/robot.yaml")),
                         ids=lambda p: p.parent.name)
def test_pieces_are_what_tostring_writes(robot_dir: Path) -> None:
    result = describe(robot_dir)
    assert result.robot is not None
    root = ET.fromstring(result.robot.facts.xml)
    pieces = urdf_prune.serialised(root)
    assert len(pieces.parts) == len(root)  # cut, not written element by element
    assert pieces.text == ET.tostring(root, encoding="unicode") == result.robot.facts.xml


def test_text_between_elements_is_written_element_by_element() -> None:
    root = ET.fromstring('<robot name="r">odd<link name="a"/>\n <link name="b"/>x</robot>')
    pieces = urdf_prune.serialised(root)
    assert pieces.parts == ('<link name="a" />\n ', '<link name="b" />x')
    assert pieces.text == ET.tostring(root, encoding="unicode")


# ---- collisions left out of what Pinocchio parses once urdfdom accepted them ----

OMNICAR = expand_urdf(ROOT / "robots" / "omnicar" / "urdf" / "omnicar.urdf.xacro", {}, {})
LF_COLLISION = ('<collision>\n      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>\n'
                '      <geometry>\n        <cylinder length="0.01" radius="0.03"/>')
assert OMNICAR.count(LF_COLLISION) == 4  # the four wheels' (the LF wheel's first)


def _cold() -> None:
    urdf_canonical._PARTS.clear()
    urdf._load_model.cache_clear()


def test_without_collisions_is_the_part_written_without_them() -> None:
    part = '\n <link name="a">\n  <collision>\n   <geometry>\n    <box size="1 1 1" />\n' \
           '   </geometry>\n  </collision>\n  <inertial>\n   <mass value="1" />\n' \
           '  </inertial>\n  <collision />\n </link>'
    assert urdf_prune.without_collisions(part) == \
        '\n <link name="a">\n  <inertial>\n   <mass value="1" />\n  </inertial>\n </link>'
    joint = '\n <gazebo>\n  <collision />\n </gazebo>'  # not a link's: kept
    assert urdf_prune.without_collisions(joint) is joint


@pytest.mark.parametrize("name", ["omnicar", "omniquad", "skidsteer", "kiwi", "octocar",
                                  "hexacar", "quadruped"])
def test_the_model_without_the_collisions_is_the_model_with_them(name: str) -> None:
    described = describe(ROOT / "robots" / name).robot
    assert described is not None
    text = described.facts.xml  # the canonical text, with every collision
    _cold()
    cold = parse_urdf(text)
    warm = parse_urdf(text.replace("<robot ", "<robot  ", 1))  # other bytes, same parts
    assert "<collision" in cold.pruned_xml and "<collision" not in warm.pruned_xml
    assert (warm.xml, warm.xml_sha256, dict(warm.joints), dict(warm.links)) == \
        (cold.xml, cold.xml_sha256, dict(cold.joints), dict(cold.links))
    assert pinocchio_model(warm.kinematic_xml()) == pinocchio_model(cold.kinematic_xml())


@pytest.mark.parametrize(("old", "new"), [
    ('type="continuous"', 'type="spinning"'),  # the first joint's type
    ('<child link="LF_WHEEL"/>', '<child link="NOWHERE"/>'),
    ('<material name="orange"/>', '<material name="undefined_colour"/>'),
    (LF_COLLISION, LF_COLLISION.replace(' radius="0.03"', "")),  # a collision refused
    (LF_COLLISION, LF_COLLISION.replace('<cylinder length="0.01" radius="0.03"/>', "")),
    ('<limit effort="10.0" velocity="30.0"/>', ""),  # none is needed by a continuous joint
])
def test_urdfdom_reports_the_same_when_parts_it_accepted_are_bare(
        old: str, new: str, monkeypatch: pytest.MonkeyPatch) -> None:
    bad = OMNICAR.replace(old, new, 1)
    assert bad != OMNICAR
    built: list[str] = []
    build = urdf._build
    monkeypatch.setattr(urdf, "_build", lambda xml: (built.append(xml), build(xml))[1])

    def outcome() -> object:
        try:
            return parse_urdf(bad)
        except UrdfParseError as exc:
            return exc.problems

    _cold()
    cold = outcome()
    parse_urdf(OMNICAR)  # every part accepted: the next text is given mostly bare
    warm = outcome()
    assert built[-1].count("<collision") < built[0].count("<collision")
    if isinstance(cold, tuple):
        assert warm == cold and cold
    else:
        assert isinstance(warm, UrdfFacts) and isinstance(cold, UrdfFacts)
        assert (warm.xml, dict(warm.joints), dict(warm.links)) == \
            (cold.xml, dict(cold.joints), dict(cold.links))
        assert pinocchio_model(warm.kinematic_xml()) == pinocchio_model(cold.kinematic_xml())
