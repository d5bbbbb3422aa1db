"""The canonical URDF text with each top-level element's part kept by its source bytes
(urdf_canonical._PARTS): a part taken from a kept one is the text writing the whole tree gives,
and a changed number in an element is written anew."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from generator.source import urdf_canonical, urdf_xml
from generator.source.load import expand_urdf
from generator.source.urdf import parse_urdf, pinocchio_model

ROOT = Path(__file__).resolve().parents[2]
OMNICAR = ROOT / "robots" / "omnicar" / "urdf" / "omnicar.urdf.xacro"
LF_ORIGIN = '<origin rpy="0 0 0" xyz="0.235 0.188 -0.03"/>\n    <axis xyz="0 1 0"/>'


def omnicar() -> str:
    return expand_urdf(OMNICAR, {}, {})


def written(text: str) -> str:
    """The canonical text the plain way: the whole tree indented and written at once."""
    root = urdf_xml.parse(text).root
    ET.indent(root, space=" ")
    return ET.tostring(root, encoding="unicode")


@pytest.fixture(autouse=True)
def forget() -> None:
    urdf_canonical._PARTS.clear()


def test_kept_parts_give_the_text_written_whole() -> None:
    text = omnicar()
    missed = urdf_canonical.canonical(urdf_xml.parse(text))[0]
    root = urdf_xml.parse(text).root
    assert len(urdf_canonical._PARTS) == len(root)
    moved = text.replace(LF_ORIGIN, LF_ORIGIN.replace("0.188", "0.25"))
    hit = urdf_canonical.canonical(urdf_xml.parse(moved))[0]  # all but one element kept
    assert missed.text == written(text)
    assert hit.text == written(moved) != missed.text
    assert len(hit.parts) == len(missed.parts)
    assert [a == b for a, b in zip(hit.parts, missed.parts, strict=True)].count(False) == 1
    assert '<origin rpy="0 0 0" xyz="0.235 0.25 -0.03" />' in hit.text


def test_a_hit_gives_the_facts_of_a_miss() -> None:
    moved = omnicar().replace(LF_ORIGIN, LF_ORIGIN.replace("0.188", "0.25"))
    parse_urdf(omnicar())
    hit = parse_urdf(moved)
    urdf_canonical._PARTS.clear()
    missed = parse_urdf(moved)
    assert (hit.xml, hit.xml_sha256, dict(hit.marks)) == \
        (missed.xml, missed.xml_sha256, dict(missed.marks))
    # Pinocchio is given the parts urdfdom accepted before without their collisions: the
    # same model as from the whole text.
    assert "<collision" in missed.pruned_xml and "<collision" not in hit.pruned_xml
    assert pinocchio_model(hit.kinematic_xml()) == pinocchio_model(missed.kinematic_xml())
    assert hit.joints["LF_WHEEL_JNT"].xyz == (0.235, 0.25, -0.03)


def test_an_element_written_differently_is_its_own_part() -> None:
    # The same element laid out another way has other source bytes, and the same part.
    a = '<robot name="r">\n  <link name="a"><visual><geometry><box size="1 1 1"/></geometry>' \
        '</visual></link>\n  <link name="b"/>\n</robot>'
    b = a.replace('<link name="a"><visual>', '<link  name="a">\n\n<visual>')
    first = urdf_canonical.canonical(urdf_xml.parse(a))[0]
    second = urdf_canonical.canonical(urdf_xml.parse(b))[0]
    assert second.text == first.text == written(b)
    assert len(urdf_canonical._PARTS) == 3


@pytest.mark.parametrize("text", [
    # A DTD can give an attribute a default value: nothing is kept.
    '<!DOCTYPE robot [<!ATTLIST link kind CDATA "x">]>\n<robot name="r">\n <link name="a"/>'
    '\n <link name="b"/>\n</robot>',
    # Text between the elements stays in the canonical text: written element by element.
    '<robot name="r">odd<link name="a"/>\n <link name="b"/>x</robot>',
])
def test_what_cannot_be_kept_is_written_as_a_whole(text: str) -> None:
    pieces = urdf_canonical.canonical(urdf_xml.parse(text))[0]
    assert pieces.text == written(text)
    assert not urdf_canonical._PARTS
    assert urdf_canonical.canonical(urdf_xml.parse(text))[0] == pieces


def test_the_default_attribute_of_a_dtd_is_in_the_text() -> None:
    text = '<!DOCTYPE robot [<!ATTLIST link kind CDATA "x">]>\n<robot name="r">\n' \
           ' <link name="a"/>\n</robot>'
    plain = '<robot name="r">\n <link name="a"/>\n</robot>'
    urdf_canonical.canonical(urdf_xml.parse(plain))[0]
    pieces = urdf_canonical.canonical(urdf_xml.parse(text))[0]
    assert pieces.parts == ('\n <link name="a" kind="x" />',)


def test_parts_stay_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(urdf_canonical._PARTS, "limit", 4)
    for k in range(3):
        text = f'<robot name="r">\n <link name="a{k}"/>\n <link name="b{k}"/>\n</robot>'
        assert urdf_canonical.canonical(urdf_xml.parse(text))[0].text == written(text)
    assert len(urdf_canonical._PARTS) == 4
    # More elements than can be kept: written whole, none kept.
    many = '<robot name="r">' + "".join(f'\n <link name="c{k}"/>' for k in range(5)) + "\n</robot>"
    assert urdf_canonical.canonical(urdf_xml.parse(many))[0].text == written(many)
    assert len(urdf_canonical._PARTS) == 4
    assert b'<link name="c0"/>\n ' not in urdf_canonical._PARTS


def test_a_record_kept_before_is_given_back_with_what_was_found_of_it() -> None:
    text = omnicar()
    first = parse_urdf(text)
    _, known = urdf_canonical.canonical(urdf_xml.parse(text))  # mostly kept: element-wise
    assert known is not None and all(r.clean for r in known)
    joint = next(r for r in known if r.text.startswith('\n <joint name="LF_WHEEL_JNT"'))
    assert joint.fact is first.joints["LF_WHEEL_JNT"]
    moved = text.replace(LF_ORIGIN, LF_ORIGIN.replace("0.188", "0.25"))
    _, again = urdf_canonical.canonical(urdf_xml.parse(moved))
    assert again is not None
    fresh = [r for r in again if r not in known]
    assert len(fresh) == 1 and not fresh[0].clean and fresh[0].fact is None
