"""generator/render/body_elements.py: the canonical URDF cut into its top-level elements,
each read from its own text as the whole tree reads it, kept by its text (a hit gives what a
miss gives, another text is another entry) in a bounded memo; a text that cannot be cut
exactly is not cut at all."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
from examples import EXAMPLES, robot

from generator.base.recent import Recent
from generator.render import body_elements
from generator.render.body_elements import Element

# Edits of omnicar's canonical URDF after which it cannot be cut exactly into its elements
# (test_bringup_view.py writes the bring-up body of each from the whole tree).
UNCUT_EDITS = [
    ('<robot name="omnicar">', '<robot xmlns:x="urn:x" name="omnicar">'),  # a namespace
    ("</robot>", " <!-- a comment -->\n</robot>"),
    ("</robot>", " text\n</robot>"),  # text between the elements
    ("</robot>", " <a />text\n</robot>"),  # text after an element
    ('<robot name="omnicar">', '<robot name="omnicar">text'),  # text before the first one
    ("</robot>", " <?pi x?>\n</robot>"),  # a processing instruction
]


@pytest.fixture(autouse=True)
def _no_element_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(body_elements, "_ELEMENTS", Recent(body_elements.ELEMENTS_KEPT))


def _from_tree(element: ET.Element) -> Element:
    meshes = [m.get("filename", "") for m in element.iter("mesh")]
    names = frozenset(e.get("name", "") for e in element.iter() if e.tag in ("link", "joint"))
    facts = (element.tag, element.get("name", ""), tuple(dict.fromkeys(f for f in meshes if f)),
             names, element.find("inertial") is not None)
    return Element(*facts, body_elements.written(element))


@pytest.mark.parametrize("name", EXAMPLES)
def test_each_element_is_read_as_the_whole_tree_reads_it(name: str) -> None:
    xml = robot(name).facts.xml
    found = body_elements.elements(xml)
    assert found is not None
    assert [e for _, e in found] == [_from_tree(e) for e in ET.fromstring(xml)]
    assert body_elements.elements(xml) == found  # from the memo: the same


def test_a_changed_number_is_another_element() -> None:
    xml = robot("omnicar").facts.xml
    origin = next(e for e in ET.fromstring(xml).iter("origin") if e.get("xyz"))
    old = f'xyz="{origin.get("xyz")}"'
    changed = xml.replace(old, 'xyz="0.125 -0.5 0.25"', 1)
    before, after = body_elements.elements(xml), body_elements.elements(changed)
    assert before is not None and after is not None
    differ = [(a, b) for a, b in zip(before, after, strict=True) if a != b]
    assert len(differ) == 1
    ((_, a), (_, b)), = differ
    assert 'xyz="0.125 -0.5 0.25"' in b.written and 'xyz="0.125 -0.5 0.25"' not in a.written
    assert len(body_elements._ELEMENTS) == len({t for t, _ in before}) + 1


def test_the_elements_kept_are_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(body_elements, "_ELEMENTS", Recent(5))
    xml = robot("omnicar").facts.xml
    first = body_elements.elements(xml)
    assert len(body_elements._ELEMENTS) == 5
    assert body_elements.elements(xml) == first


@pytest.mark.parametrize("change", [
    *UNCUT_EDITS,
    ('<robot name="omnicar">', '<?xml version="1.0"?><robot name="omnicar">'),
    ("\n</robot>", "\n</robot>\n<robot />"),  # more after the document
])
def test_a_text_that_cannot_be_cut_exactly_is_not_cut(change: tuple[str, str]) -> None:
    xml = robot("omnicar").facts.xml
    changed = xml.replace(*change)
    assert changed != xml
    assert body_elements.elements(changed) is None
