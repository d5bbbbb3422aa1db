"""generator/render/bringup_view.py: the mock URDF's body written from the canonical text of
each unchanged element (shared by the variants) is the body written from the tree."""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET

import pytest
from examples import EXAMPLES, robot

from generator.model.robot import Robot
from generator.render import bringup_view as bringup
from generator.render import view


def _from_tree(model: Robot) -> bringup.BringupView:
    """Every element written from the tree: what the body was before the texts were kept."""
    return bringup.bringup_view(model, "t", view._urdf_root(model)[0])


def _with_xml(model: Robot, xml: str) -> Robot:
    return dataclasses.replace(model, facts=dataclasses.replace(model.facts, xml=xml))


@pytest.fixture(autouse=True)
def _empty_cache() -> None:
    bringup._reindented.cache_clear()


@pytest.mark.parametrize("name", EXAMPLES)
def test_the_body_from_the_texts_is_the_body_from_the_tree(name: str) -> None:
    model = robot(name)
    root, written = view._urdf_root(model)
    assert len(written) == len(root)  # every element of the examples taken from its text
    missed = bringup.bringup_view(model, "t", root, written)
    hit = bringup.bringup_view(model, "t", *view._urdf_root(model))
    assert bringup._reindented.cache_info().hits == len(root)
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
    bringup.bringup_view(model, "t", *view._urdf_root(model))  # the unchanged ones cached
    fast = bringup.bringup_view(changed, "t", *view._urdf_root(changed))
    assert fast == _from_tree(changed)
    assert fast.inertia_link == f"{link}_inertia"
    assert '<mesh filename="meshes/wheel.stl" />' in fast.urdf_body and str(mesh) not in \
        fast.urdf_body
    moved = ET.fromstring(f"<robot>{fast.urdf_body}</robot>")
    assert next(e for e in moved.findall("link") if e.get("name") == link).find(
        "inertial") is None


def test_a_changed_number_changes_the_body() -> None:
    model = robot("omnicar")
    before = bringup.bringup_view(model, "t", *view._urdf_root(model)).urdf_body
    origin = next(e for e in ET.fromstring(model.facts.xml).iter("origin") if e.get("xyz"))
    old = f'xyz="{origin.get("xyz")}"'
    assert model.facts.xml.count(old) >= 1
    new = 'xyz="0.125 -0.5 0.25"'
    changed = _with_xml(model, model.facts.xml.replace(old, new, 1))
    after = bringup.bringup_view(changed, "t", *view._urdf_root(changed))
    assert after == _from_tree(changed)
    assert after.urdf_body != before and after.urdf_body.count(new) == before.count(new) + 1


@pytest.mark.parametrize("change", [
    ('<robot name="omnicar">', '<robot xmlns:x="urn:x" name="omnicar">'),  # a namespace
    ("</robot>", " <!-- a comment -->\n</robot>"),
    ("</robot>", " text\n</robot>"),  # text between the elements
])
def test_texts_that_cannot_be_cut_exactly_are_written_from_the_tree(
        change: tuple[str, str]) -> None:
    model = robot("omnicar")
    xml = model.facts.xml.replace(*change)
    assert xml != model.facts.xml
    changed = _with_xml(model, xml)
    root, written = view._urdf_root(changed)
    assert written == {}
    assert bringup.bringup_view(changed, "t", root, written) == _from_tree(changed)
