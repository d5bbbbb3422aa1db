"""URDF facts of the example models, xacro expansion with `$(find)` through urdf.packages,
and plain .urdf files."""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import pytest
from xacro import substitution_args

from generator.source import urdf_canonical
from generator.source.load import UrdfLoadError, expand_urdf
from generator.source.urdf import JointFact, Limits, UrdfFacts, UrdfParseError, parse_urdf

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = ROOT / "robots"
MULINEX = {"mulinex_description": ROBOTS / "omniquad/urdf/mulinex_description"}
LEGS = ("LF", "LH", "RF", "RH")
HALF_PI = math.pi / 2


@cache
def facts(robot: str, feet: str = "mecanum") -> UrdfFacts:
    file = ROBOTS / robot / "urdf" / f"{robot}.urdf.xacro"
    args = {"feet": feet} if robot == "omniquad" else {}
    packages = MULINEX if robot == "omniquad" else {}
    return parse_urdf(expand_urdf(file, args, packages))


def approx(v: tuple[float, ...]) -> object:
    return pytest.approx(v, abs=1e-12)


def test_omnicar_wheels() -> None:
    f = facts("omnicar")
    assert (f.robot_name, f.root_link) == ("omnicar", "base_footprint")
    assert f.joints["LF_WHEEL_JNT"] == JointFact(
        name="LF_WHEEL_JNT", type="continuous", parent="base_link", child="LF_WHEEL",
        axis=(0.0, 1.0, 0.0), xyz=(0.235, 0.188, -0.03), rpy=(0.0, 0.0, 0.0),
        limits=Limits(None, None, 10.0, 30.0), mimic=None)
    axes = {p: f.joints[f"{p}_WHEEL_JNT"].axis for p in LEGS}
    assert axes == {"LF": (0.0, 1.0, 0.0), "LH": (0.0, 1.0, 0.0),
                    "RF": (0.0, -1.0, 0.0), "RH": (0.0, -1.0, 0.0)}
    origins = {p: f.joints[f"{p}_WHEEL_JNT"].xyz for p in LEGS}
    assert origins == {"LF": (0.235, 0.188, -0.03), "LH": (-0.235, 0.188, -0.03),
                       "RF": (0.235, -0.188, -0.03), "RH": (-0.235, -0.188, -0.03)}
    # the hub is a thin disc: not the rolling radius
    hub = f.links["RF_WHEEL"].shapes
    assert [(s.kind, s.role, s.radius, s.length) for s in hub] == [
        ("cylinder", "collision", 0.03, 0.01), ("cylinder", "visual", 0.03, 0.01)]
    assert hub[0].rpy == (HALF_PI, 0.0, 0.0)


def test_omnicar_rollers() -> None:
    f = facts("omnicar")
    # + the inertia-free root base_footprint and its fixed joint
    assert len(f.joints) == 1 + 4 * 9 and len(f.links) == 2 + 4 * 9
    rollers = [j.name for j in f.child_joints("RF_WHEEL")]
    assert rollers == [f"RF_ROLLER_{i}" for i in range(8)]
    assert [j.name for j in f.subtree_joints("base_link")][:3] == [
        "LF_WHEEL_JNT", "LF_ROLLER_0", "LF_ROLLER_1"]
    bottom = f.joints["RF_ROLLER_0"]
    assert (bottom.type, bottom.parent, bottom.child, bottom.limits) == (
        "continuous", "RF_WHEEL", "RF_ROLLER_0_LINK", None)
    assert bottom.xyz == approx((0.0, 0.0, -0.038))
    s = math.sqrt(0.5)
    # contact roller axis (1, -s, 0)/sqrt(2): s = +1 for LF/RH, -1 for LH/RF
    assert f.joints["LF_ROLLER_0"].axis == approx((s, -s, 0.0))
    assert f.joints["RF_ROLLER_0"].axis == approx((s, s, 0.0))
    assert f.joints["RF_ROLLER_2"].rpy == approx((0.0, HALF_PI, 0.0))
    shapes = f.links["RF_ROLLER_0_LINK"].shapes
    assert [(s.kind, s.radius, s.length) for s in shapes] == [("cylinder", 0.012, 0.03)] * 2
    assert shapes[0].rpy == approx((HALF_PI, 0.0, -math.pi / 4))


def test_omniquad_legs() -> None:
    f = facts("omniquad")
    assert (f.robot_name, f.root_link) == ("omniquad", "base_footprint")
    hfe = f.joints["LF_HFE"]
    assert (hfe.type, hfe.parent, hfe.child, hfe.axis, hfe.xyz) == (
        "revolute", "base_link", "LF_UPPER_LEG", (0.0, 1.0, 0.0), (0.235, 0.15, 0.0))
    assert hfe.limits == Limits(-2.1, 2.1, 20.0, 20.0)
    assert hfe.bounded and hfe.movable
    kfe = f.joints["RH_KFE"]
    assert (kfe.parent, kfe.child, kfe.xyz) == ("RH_UPPER_LEG", "RH_LOWER_LEG", (0.0, 0.0, -0.2))
    assert kfe.limits == Limits(-2.6, 2.6, 20.0, 20.0)
    assert sorted(f.joints) == sorted(["base_footprint_joint", *(
        f"{leg}_{j}" for leg in LEGS for j in ("HFE", "KFE", "WHEEL_JNT"))])


def test_omniquad_wheels() -> None:
    f = facts("omniquad")
    axes = {p: f.joints[f"{p}_WHEEL_JNT"].axis for p in LEGS}
    assert axes == {"LF": (0.0, -1.0, 0.0), "LH": (0.0, -1.0, 0.0),
                    "RF": (0.0, 1.0, 0.0), "RH": (0.0, 1.0, 0.0)}
    wheel = f.joints["RF_WHEEL_JNT"]
    assert (wheel.type, wheel.parent, wheel.child, wheel.xyz) == (
        "continuous", "RF_LOWER_LEG", "RF_WHEEL", (0.0, -0.038, -0.2))
    assert wheel.limits == Limits(None, None, 5.0, 30.0)
    assert not wheel.bounded
    shapes = f.links["LF_WHEEL"].shapes
    assert [(s.kind, s.role, s.radius, s.length) for s in shapes] == [
        ("cylinder", "collision", 0.05, 0.03), ("cylinder", "visual", 0.05, 0.03)]


def test_omniquad_point_feet() -> None:
    f = facts("omniquad", feet="point")
    assert "LF_WHEEL_JNT" not in f.joints
    foot = f.joints["LF_FOOT_JNT"]
    assert (foot.type, foot.movable, foot.child, foot.limits) == ("fixed", False, "LF_FOOT", None)
    assert [(s.kind, s.radius) for s in f.links["LF_FOOT"].shapes] == [("sphere", 0.02)] * 2


def test_quadruped() -> None:
    f = facts("quadruped")
    assert len(f.joints) == 17  # 12 leg joints, 4 feet, base_footprint_joint
    haa = f.joints["LH_HAA"]
    assert (haa.type, haa.axis, haa.xyz, haa.parent, haa.child) == (
        "revolute", (1.0, 0.0, 0.0), (-0.235, 0.15, 0.0), "base_link", "LH_HIP")
    assert haa.limits == Limits(-0.8, 0.8, 20.0, 20.0)
    assert f.joints["LH_HFE"].parent == "LH_HIP"
    assert f.joints["LF_FOOT_JNT"].type == "fixed"
    assert [s.kind for s in f.links["base_link"].shapes] == ["box", "box"]
    lower = f.links["LF_LOWER_LEG"].shapes[0]
    assert (lower.kind, lower.radius, lower.length, lower.xyz) == (
        "cylinder", 0.015, 0.2, (0.0, 0.0, -0.1))


def test_skidsteer() -> None:
    f = facts("skidsteer")
    wheels = sorted(f"{side}_{pos}_wheel_joint" for side in ("left", "right")
                    for pos in ("front", "rear"))
    assert sorted(f.joints) == ["base_footprint_joint", *wheels]
    assert all(f.joints[j].axis == (0.0, 1.0, 0.0) and f.joints[j].type == "continuous"
               for j in wheels)
    assert f.joints["left_rear_wheel_joint"].xyz == (-0.235, 0.175, -0.04)
    assert [(s.kind, s.radius, s.length) for s in f.links["left_rear_wheel"].shapes] == [
        ("cylinder", 0.05, 0.04)] * 2


def test_find_resolves_through_packages_only_while_expanding() -> None:
    original = substitution_args._eval_find
    xml = expand_urdf(ROBOTS / "omniquad/urdf/omniquad.urdf.xacro", {}, MULINEX)
    assert 'name="LF_WHEEL_JNT"' in xml  # the xacro arg default feet=mecanum
    assert substitution_args._eval_find is original
    assert substitution_args._eval_dict["find"] is original


def test_find_of_an_unmapped_package_names_it() -> None:
    other = {"mulinex_descr": MULINEX["mulinex_description"]}
    with pytest.raises(UrdfLoadError) as err:
        expand_urdf(ROBOTS / "omniquad/urdf/omniquad.urdf.xacro", {}, other)
    assert str(err.value) == (
        "xacro failed: $(find mulinex_description): package 'mulinex_description' is not in "
        "urdf.packages (did you mean 'mulinex_descr'?); map it to its directory there "
        "(e.g. `packages: {mulinex_description: ../mulinex_description}`)")


def test_find_to_a_copy_of_the_package(tmp_path: Path) -> None:
    """The mapping decides which directory `$(find)` returns."""
    copy = tmp_path / "mulinex_description" / "urdf"
    copy.mkdir(parents=True)
    leg = (MULINEX["mulinex_description"] / "urdf/leg.xacro").read_text()
    (copy / "leg.xacro").write_text(leg.replace('value="-2.1"', 'value="-1.5"'))
    xml = expand_urdf(ROBOTS / "omniquad/urdf/omniquad.urdf.xacro", {},
                      {"mulinex_description": copy.parent})
    limits = parse_urdf(xml).joints["LF_HFE"].limits
    assert limits is not None and (limits.lower, limits.upper) == (-1.5, 2.1)


def test_plain_urdf_file(tmp_path: Path) -> None:
    """A .urdf is read as is (no xacro), and gives the same facts as its xacro source."""
    xml = expand_urdf(ROBOTS / "skidsteer/urdf/skidsteer.urdf.xacro", {}, {})
    plain = tmp_path / "skidsteer.urdf"
    plain.write_text(xml, encoding="utf-8")
    assert expand_urdf(plain, {"ignored": "x"}, {}) == xml
    again = parse_urdf(expand_urdf(plain, {}, {}))
    assert again.joints == facts("skidsteer").joints
    assert again.links == facts("skidsteer").links


def test_missing_file() -> None:
    with pytest.raises(UrdfLoadError, match=r"there is no file .*nothing\.urdf"):
        expand_urdf(ROOT / "nothing.urdf", {}, {})


def test_omitted_axis_and_limits_use_urdf_defaults() -> None:
    facts_ = parse_urdf(
        '<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
        '<limit effort="1" velocity="2"/></joint>'
        '<joint name="k" type="prismatic"><parent link="b"/><child link="c"/>'
        '<axis xyz="0 0 2"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>'
        '</robot>')
    j = facts_.joints["j"]
    assert j.axis == (1.0, 0.0, 0.0)
    assert j.limits == Limits(0.0, 0.0, 1.0, 2.0)
    assert not j.bounded  # lower == upper: no usable range
    assert facts_.joints["k"].axis == (0.0, 0.0, 1.0)  # normalised
    assert facts_.root_link == "a"


@pytest.mark.parametrize(("xml", "message"), [
    ("<robot", "the URDF is not well-formed XML"),
    ("<model name='m'/>", "the root element is <model>, expected <robot>"),
])
def test_refused_urdf(xml: str, message: str) -> None:
    with pytest.raises(UrdfParseError, match=message):
        parse_urdf(xml)


# ---- what is kept in each top-level element's record (urdf_canonical.Part: clean, fact) ----

def _omnicar_text() -> str:
    return expand_urdf(ROBOTS / "omnicar" / "urdf" / "omnicar.urdf.xacro", {}, {})


def _forget() -> None:
    urdf_canonical._PARTS.clear()


def test_facts_kept_by_element_text_are_the_facts_read_again() -> None:
    _forget()
    missed = parse_urdf(_omnicar_text())
    facts = [r.fact for r in urdf_canonical._PARTS.values() if r.fact is not None]
    assert len(facts) == len(missed.joints) + len(missed.links)
    assert all(r.clean for r in urdf_canonical._PARTS.values())
    hit = parse_urdf(_omnicar_text())
    assert hit.joints["LF_WHEEL_JNT"] is missed.joints["LF_WHEEL_JNT"]  # taken, not read
    _forget()
    again = parse_urdf(_omnicar_text())
    assert hit == missed == again
    assert (dict(hit.joints), dict(hit.links), hit.xml) == \
        (dict(again.joints), dict(again.links), again.xml)


def test_a_changed_number_in_a_kept_element_is_read() -> None:
    _forget()
    before = parse_urdf(_omnicar_text())
    old = '<origin rpy="0 0 0" xyz="0.235 0.188 -0.03"/>\n    <axis xyz="0 1 0"/>'
    assert _omnicar_text().count(old) == 1  # the LF wheel's joint
    after = parse_urdf(_omnicar_text().replace(old, old.replace("0.188", "0.25")))
    assert after.joints["LF_WHEEL_JNT"].xyz == (0.235, 0.25, -0.03)
    assert before.joints["LF_WHEEL_JNT"].xyz == (0.235, 0.188, -0.03)
    assert {n: j for n, j in after.joints.items() if n != "LF_WHEEL_JNT"} == \
        {n: j for n, j in before.joints.items() if n != "LF_WHEEL_JNT"}


def test_a_bad_number_in_an_element_like_a_clean_one_is_reported() -> None:
    _forget()
    parse_urdf(_omnicar_text())  # every element found clean
    bad = _omnicar_text().replace('<mass value="12.0"/>', '<mass value="-12.0"/>', 1)
    with pytest.raises(UrdfParseError) as cached:
        parse_urdf(bad)
    _forget()
    with pytest.raises(UrdfParseError) as fresh:
        parse_urdf(bad)
    assert cached.value.problems == fresh.value.problems
    (problem,) = cached.value.problems
    assert problem.path == "link[base_link].inertial.mass.value"
    assert problem.message.startswith("-12 is not a valid mass")
