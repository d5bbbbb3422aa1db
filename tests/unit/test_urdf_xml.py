"""Where each URDF element starts: urdf_xml keeps expat's byte offset and works the line and
column out of it when an element is marked; they must be the ones expat itself reports."""

from __future__ import annotations

from pathlib import Path
from xml.parsers import expat

import pytest

from generator.base.diagnostics import Mark
from generator.source import urdf_xml
from generator.source.load import expand_urdf

ROOT = Path(__file__).resolve().parents[2]


def expat_marks(text: str) -> list[tuple[str, Mark]]:
    """(tag, where expat says it starts) of every element, in document order."""
    parser = expat.ParserCreate()
    found: list[tuple[str, Mark]] = []

    def start(tag: str, _: dict[str, str]) -> None:
        found.append((tag, Mark(parser.CurrentLineNumber, parser.CurrentColumnNumber + 1)))

    parser.StartElementHandler = start
    parser.Parse(text, True)
    return found


TEXTS = {
    "line breaks of each kind": '<robot name="r">\r\n <link name="a"/>\r<link name="b"/>\n'
                                '\n  <joint name="j"\r\n type="fixed"><parent link="a"/>'
                                '<child link="b"/></joint></robot>',
    "characters of two, three and four bytes": '<robot name="é€😀">\n <link name="ü"><visual>'
                                               '<origin xyz="0 0 0"/></visual></link>  '
                                               '<link name="😀😀"/><link name="x"/></robot>',
    "a comment and a declaration": '<?xml version="1.0"?>\n<!-- é -->\n<robot name="r">'
                                   '<!-- <link name="no"/> --><link name="a"/></robot>',
    "omnicar": expand_urdf(ROOT / "robots/omnicar/urdf/omnicar.urdf.xacro", {}, {}),
}


@pytest.mark.parametrize("text", TEXTS.values(), ids=TEXTS.keys())
def test_marks_are_where_expat_says_each_element_starts(text: str) -> None:
    doc = urdf_xml.parse(text)
    assert [(e.tag, doc.mark(e)) for e in doc.root.iter()] == expat_marks(text)


def test_an_attribute_is_marked_where_it_is_written() -> None:
    text = '<robot name="r">\r\n<link name="a">\n <inertial><mass\n   value="-1"/></inertial>' \
           '</link></robot>'
    doc = urdf_xml.parse(text)
    mass = doc.root.find("link/inertial/mass")
    assert mass is not None
    assert doc.mark(mass) == Mark(3, 12)
    assert doc.mark(mass, "value") == Mark(4, 4)
    assert doc.mark(mass, "absent") == Mark(3, 12)


def test_a_document_type_declaration_is_noticed() -> None:
    assert urdf_xml.parse('<!DOCTYPE robot>\n<robot name="r"/>').dtd
    assert not urdf_xml.parse('<robot name="r"/>').dtd


def test_lazy_marks_are_the_marks_of_their_elements_and_a_later_key_wins() -> None:
    text = TEXTS["omnicar"]
    doc = urdf_xml.parse(text)
    pairs = [(f"{e.tag} {e.get('name', '')}", e) for e in doc.root]
    pairs.append(("link base_link", doc.root[-1]))  # a key given twice: the later element
    marks = urdf_xml.Marks(doc, iter(pairs))
    expected = {key: doc.mark(elem) for key, elem in pairs}
    assert marks["link base_link"] == doc.mark(doc.root[-1]) != doc.mark(doc.root.find("link"))
    assert dict(marks) == expected and len(marks) == len(expected)
    assert marks.get("link absent") is None


def test_lazy_marks_keep_neither_the_tree_nor_the_text() -> None:
    import gc
    import weakref

    doc = urdf_xml.parse(TEXTS["characters of two, three and four bytes"])
    expected = {f"{e.tag} {e.get('name', '')}": doc.mark(e) for e in doc.root}
    marks = urdf_xml.Marks(doc, ((f"{e.tag} {e.get('name', '')}", e) for e in doc.root))
    root = weakref.ref(doc.root)
    del doc
    gc.collect()
    assert root() is None  # the tree is gone, the marks are still known
    assert dict(marks) == expected
