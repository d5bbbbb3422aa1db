"""Top-level URDF elements kept by their source bytes (urdf_elements._KEPT): a URDF parsed
around the kept elements is the URDF parsed whole — same elements, attributes and marks —
and whatever could change the meaning of a kept slice is parsed whole."""

from __future__ import annotations

import random
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest

from generator.base.diagnostics import Mark
from generator.source import urdf_elements, urdf_xml
from generator.source.load import expand_urdf
from generator.source.urdf import parse_urdf

ROOT = Path(__file__).resolve().parents[2]
OMNICAR = expand_urdf(ROOT / "robots" / "omnicar" / "urdf" / "omnicar.urdf.xacro", {}, {})
LF_ORIGIN = '<origin rpy="0 0 0" xyz="0.235 0.188 -0.03"/>\n    <axis xyz="0 1 0"/>'
MOVED = OMNICAR.replace(LF_ORIGIN, LF_ORIGIN.replace("0.188", "0.25"))


def seen(doc: urdf_xml.UrdfXml) -> list[tuple[str, dict[str, str], str, Any]]:
    """What the stages read of each element, in document order, with its mark."""
    return [(e.tag, dict(e.attrib), (e.text or "").strip(), doc.mark(e)) for e in doc.root.iter()]


def reused(text: str) -> bool:
    return urdf_elements._reuse(text, text.encode()) is not None


@pytest.fixture(autouse=True)
def forget() -> None:
    urdf_elements._KEPT.clear()


def test_a_variant_is_parsed_around_the_kept_elements() -> None:
    first = urdf_elements.parse(OMNICAR)
    assert len(urdf_elements._KEPT) == len(first.root) - 1  # all but the last element
    assert reused(MOVED)
    second = urdf_elements.parse(MOVED)
    whole = urdf_xml.parse(MOVED)
    assert seen(second) == seen(whole)
    shared = [a is b for a, b in zip(first.root, second.root, strict=True)]
    assert shared.count(False) == 2  # the moved joint, and the last element (not kept)
    joint = second.root.find("joint[@name='LF_WHEEL_JNT']/origin")
    assert joint is not None and joint.get("xyz") == "0.235 0.25 -0.03"


def test_the_facts_of_a_reused_parse_are_those_of_a_whole_one() -> None:
    parse_urdf(OMNICAR)
    kept = parse_urdf(MOVED)
    urdf_elements._KEPT.clear()
    whole = parse_urdf(MOVED)
    assert (kept.xml, kept.pruned_xml, dict(kept.marks), dict(kept.joints), dict(kept.links)) \
        == (whole.xml, whole.pruned_xml, dict(whole.marks), dict(whole.joints), dict(whole.links))


# The LF wheel's link, written on its lines, up to the next top-level element.
_LF_WHEEL = re.search(r'  <link name="LF_WHEEL">\n.*?\n(?=  <[^/])', OMNICAR, re.S)
assert _LF_WHEEL is not None
SLICE = _LF_WHEEL.group()


@pytest.mark.parametrize("text", [
    # A kept slice (up to the "<" of a line indented by two spaces) inside a comment or a
    # CDATA section is no element: parsed whole.
    OMNICAR.replace(SLICE, f"  <!--\n{SLICE}  <x -->\n", 1),
    OMNICAR.replace(SLICE, f"  <visual><![CDATA[\n{SLICE}  <x ]]></visual>\n", 1),
    # Nested in another element.
    OMNICAR.replace(SLICE, f"  <gazebo>\n{SLICE}  <x/>\n  </gazebo>\n", 1),
    # A DTD can give the kept elements' attributes defaults.
    OMNICAR.replace("<robot ", '<!DOCTYPE robot [<!ATTLIST link kind CDATA "x">]>\n<robot ', 1),
])
def test_what_changes_the_meaning_of_a_kept_slice_is_parsed_whole(text: str) -> None:
    urdf_elements.parse(OMNICAR)
    assert text != OMNICAR
    assert not reused(text)
    assert seen(urdf_elements.parse(text)) == seen(urdf_xml.parse(text))


def test_an_element_written_twice_is_two_elements() -> None:
    urdf_elements.parse(OMNICAR)
    twice = MOVED.replace(SLICE, SLICE + SLICE, 1)
    doc = urdf_elements.parse(twice)
    assert seen(doc) == seen(urdf_xml.parse(twice))
    first, second = doc.root.findall("link[@name='LF_WHEEL']")
    assert first is not second
    assert doc.mark(second).line == doc.mark(first).line + SLICE.count("\n")


def test_a_dtd_default_reaches_the_elements_like_kept_ones() -> None:
    urdf_elements.parse(OMNICAR)
    text = OMNICAR.replace("<robot ", '<!DOCTYPE robot [<!ATTLIST link kind CDATA "x">]>\n'
                           "<robot ", 1)
    link = urdf_elements.parse(text).root.find("link")
    assert link is not None and link.get("kind") == "x"


@pytest.mark.parametrize("text", [
    MOVED.replace('<joint name="LF_WHEEL_JNT"', '<joint name="LF_WHEEL_JNT" name="x"', 1),
    MOVED.replace("</robot>", ""),
    MOVED.replace(SLICE, SLICE + "  </link>\n", 1),
])
def test_a_malformed_variant_is_refused_as_when_parsed_whole(text: str) -> None:
    urdf_elements.parse(OMNICAR)
    with pytest.raises(urdf_xml.XmlSyntaxError) as kept:
        urdf_elements.parse(text)
    with pytest.raises(urdf_xml.XmlSyntaxError) as whole:
        urdf_xml.parse(text)
    assert (kept.value.mark, str(kept.value)) == (whole.value.mark, str(whole.value))


def test_kept_elements_keep_their_meaning_after_the_canonical_text_is_written() -> None:
    # Writing the canonical text indents the kept elements (shared by the trees): only their
    # whitespace changes, so a later variant still parses to the same elements.
    parse_urdf(OMNICAR)
    parse_urdf(MOVED)
    again = MOVED.replace("0.25", "0.26")
    assert seen(urdf_elements.parse(again)) == seen(urdf_xml.parse(again))
    root = urdf_elements.parse(again).root
    ET.indent(root, space=" ")
    assert parse_urdf(again).xml == ET.tostring(root, encoding="unicode")


def test_kept_elements_stay_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(urdf_elements._KEPT, "limit", 10)
    urdf_elements.parse(OMNICAR)  # more elements than can be kept: none kept
    assert not urdf_elements._KEPT
    text = '<robot name="r">\n' + "".join(f'  <link name="l{k}"/>\n' for k in range(8)) + \
        "</robot>\n"
    urdf_elements.parse(text)
    urdf_elements.parse(text.replace('"l0"', '"m0"'))
    assert len(urdf_elements._KEPT) == 7
    urdf_elements.parse(text.replace("l", "n"))
    assert len(urdf_elements._KEPT) == 10


def _mutated(text: str, rng: random.Random) -> str:
    """`text` with one random edit: lines commented out, wrapped in CDATA, dropped, indented,
    doubled, edited; or a top-level element doubled."""
    lines = text.split("\n")
    k = rng.randrange(2, len(lines) - 2)
    edit = rng.randrange(8)
    if edit == 0:
        lines[k:k + 2] = ["  <!--", *lines[k:k + 2], "  -->"]
    elif edit == 1:
        lines[k:k + 2] = ["  <![CDATA[", *lines[k:k + 2], "  ]]>"]
    elif edit == 2:
        del lines[k]
    elif edit == 3:
        lines[k] = "  " + lines[k]
    elif edit == 4:
        lines.insert(k, lines[k])
    elif edit == 5:
        lines[k] = lines[k].replace("0", "1").replace('"', "'", 1)
    elif edit == 6:
        lines[k] += "\r x"
    else:
        tops = [m.start() for m in re.finditer(r"\n  <(?![/!?])", text)]
        i = rng.randrange(len(tops) - 1)
        return text[:tops[i + 1]] + text[tops[i]:tops[i + 1]] + text[tops[i + 1]:]
    return "\n".join(lines)


def test_edited_variants_parse_as_when_parsed_whole() -> None:
    rng = random.Random(25)
    outcomes = {"reused": 0, "whole": 0, "refused": 0}
    for _ in range(150):
        text = _mutated(rng.choice([OMNICAR, MOVED]), rng)
        try:
            whole = urdf_xml.parse(text)
        except urdf_xml.XmlSyntaxError as exc:
            with pytest.raises(urdf_xml.XmlSyntaxError) as again:
                urdf_elements.parse(text)
            assert (again.value.mark, str(again.value)) == (exc.mark, str(exc))
            outcomes["refused"] += 1
            continue
        outcomes["reused" if reused(text) else "whole"] += 1
        assert seen(urdf_elements.parse(text)) == seen(whole)
    assert outcomes["reused"] > 50 and outcomes["refused"] > 10  # both ways were taken


def test_the_offsets_inside_kept_subtrees_are_added_when_first_marked() -> None:
    urdf_elements.parse(OMNICAR)
    doc = urdf_elements.parse(MOVED)
    assert doc.pending  # the kept subtrees' inner elements: not yet in `offsets`
    inner = doc.root.find("link[@name='LF_WHEEL']/visual/geometry/cylinder")
    assert inner is not None and inner not in doc.offsets
    whole = urdf_xml.parse(MOVED)
    same = whole.root.find("link[@name='LF_WHEEL']/visual/geometry/cylinder")
    assert same is not None and doc.mark(inner) == whole.mark(same) != Mark(1, 1)
    assert not doc.pending and inner in doc.offsets
