"""generator/render/bringup_view.py: the mock URDF's body written from the texts of the
URDF's elements (body_elements, kept for the next robots) is the body written from the
whole tree."""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET

import pytest
from examples import EXAMPLES, robot
from test_body_elements import UNCUT_EDITS

from generator.base.recent import Recent
from generator.model.robot import Robot
from generator.render import body_elements
from generator.render import bringup_view as bringup


def _from_tree(model: Robot) -> bringup.BringupView:
    """Every element written from the whole tree: the reference."""
    return bringup.bringup_view(model, "t", bringup.urdf_root(model))


def _with_xml(model: Robot, xml: str) -> Robot:
    return dataclasses.replace(model, facts=dataclasses.replace(model.facts, xml=xml))


@pytest.fixture(autouse=True)
def _no_element_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(body_elements, "_ELEMENTS", Recent(body_elements.ELEMENTS_KEPT))


@pytest.mark.parametrize("name", EXAMPLES)
def test_the_body_from_the_texts_is_the_body_from_the_tree(name: str) -> None:
    model = robot(name)
    found = body_elements.elements(model.facts.xml)
    assert found is not None  # every example cut into its elements
    assert len(found) == len(ET.fromstring(model.facts.xml))
    missed = bringup.bringup(model, "t")
    assert len(body_elements._ELEMENTS) == len({text for text, _ in found})
    hit = bringup.bringup(model, "t")  # every element kept
    assert missed == hit == _from_tree(model)


@pytest.mark.parametrize("name", ["omnicar", "kiwi"])
def test_changed_elements_are_written_from_the_tree(name: str) -> None:
    """The root link whose inertia moves, the two elements added for it and a mesh made
    portable: the same body as from the tree, with each change in it."""
    model = robot(name)
    link = model.facts.root_link
    xml = model.facts.xml.replace(
        f'<link name="{link}" />',
        f'<link name="{link}">\n  <inertial>\n   <mass value="1.5" />\n  </inertial>\n </link>')
    mesh = model.source.parent / "meshes" / "wheel.stl"
    xml = xml.replace("<geometry>", f'<geometry>\n     <mesh filename="{mesh}" />', 1)
    assert xml.count("<mass") == model.facts.xml.count("<mass") + 1 and str(mesh) in xml
    changed = _with_xml(model, xml)
    bringup.bringup(model, "t")  # the unchanged ones kept
    fast = bringup.bringup(changed, "t")
    assert fast == _from_tree(changed)
    assert fast.inertia_link == f"{link}_inertia"
    assert fast.links[fast.links.index(link) + 1] == fast.inertia_link
    assert '<mesh filename="meshes/wheel.stl" />' in fast.urdf_body and str(mesh) not in \
        fast.urdf_body
    moved = ET.fromstring(f"<robot>{fast.urdf_body}</robot>")
    assert next(e for e in moved.findall("link") if e.get("name") == link).find(
        "inertial") is None


def test_a_taken_name_is_not_given_to_the_inertia_link() -> None:
    model = robot("omnicar")
    link = model.facts.root_link
    xml = model.facts.xml.replace(
        f'<link name="{link}" />',
        f'<link name="{link}">\n  <inertial>\n   <mass value="1.5" />\n  </inertial>\n </link>'
        f'\n <link name="{link}_inertia" />')
    changed = _with_xml(model, xml)
    fast = bringup.bringup(changed, "t")
    assert fast == _from_tree(changed)
    assert fast.inertia_link == f"{link}_inertia_"


def test_a_changed_number_changes_the_body() -> None:
    model = robot("omnicar")
    before = bringup.bringup(model, "t").urdf_body
    origin = next(e for e in ET.fromstring(model.facts.xml).iter("origin") if e.get("xyz"))
    old = f'xyz="{origin.get("xyz")}"'
    assert model.facts.xml.count(old) >= 1
    new = 'xyz="0.125 -0.5 0.25"'
    changed = _with_xml(model, model.facts.xml.replace(old, new, 1))
    after = bringup.bringup(changed, "t")
    assert after == _from_tree(changed)
    assert after.urdf_body != before and after.urdf_body.count(new) == before.count(new) + 1


def test_the_elements_kept_are_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(body_elements, "_ELEMENTS", Recent(5))
    model = robot("omnicar")
    assert bringup.bringup(model, "t") == _from_tree(model)
    assert len(body_elements._ELEMENTS) == 5
    assert bringup.bringup(model, "t") == _from_tree(model)


@pytest.mark.parametrize("change", UNCUT_EDITS)
def test_texts_that_cannot_be_cut_exactly_are_written_from_the_tree(
        change: tuple[str, str]) -> None:
    model = robot("omnicar")
    xml = model.facts.xml.replace(*change)
    assert xml != model.facts.xml
    changed = _with_xml(model, xml)
    assert body_elements.elements(xml) is None
    assert bringup.bringup(changed, "t") == _from_tree(changed)
