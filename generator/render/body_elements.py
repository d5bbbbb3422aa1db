"""The canonical URDF (UrdfFacts.xml, as ET.indent(space=" ") and ET.tostring wrote it) cut
into its top-level elements, each read from its own text: what the mock URDF's body needs to
know of it, and the element as the body writes it. The elements are kept for the next robots
of the run (base/recent.py, keyed by the element's text: another text is another entry): a
fleet's variants share most of their elements, so a robot parses only those that differ, not
the whole document.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

from generator.base.recent import Recent
from generator.source.urdf_prune import top_level

ELEMENTS_KEPT = 1024  # about 1 MB: the elements of 13 omnicars (78 each)


@dataclass(frozen=True)
class Element:
    tag: str
    name: str
    meshes: tuple[str, ...]  # every mesh filename in it (not empty), once, in document order
    names: frozenset[str]  # the names of it and of every link or joint in it
    inertial: bool  # it has an <inertial> child
    written: str  # as the mock URDF's body writes it (written())


_ELEMENTS: Recent[str, Element] = Recent(ELEMENTS_KEPT)


def elements(xml: str) -> list[tuple[str, Element]] | None:
    """Each top-level element of `xml`, its text and what it holds, in order; None when the
    text cannot be cut exactly into its elements: namespaces (an element alone would be read
    otherwise), comments, CDATA or a DOCTYPE ("<!"), text between the elements or around them,
    cuts that do not fall one per element (urdf_prune.top_level)."""
    if "xmlns" in xml or "<!" in xml:
        return None
    cut = top_level(xml, xml.count("\n <") - xml.count("\n </"))
    if cut is None or not _only_a_tag(cut.start) or not _only_a_tag(cut.end) \
            or not cut.end.lstrip().startswith("</") or cut.start.rstrip().endswith("/>"):
        return None
    found = []
    for part in cut.parts:  # "\n " and one element, if only whitespace follows it
        text = part[2:]
        element = _ELEMENTS.get(text)
        if element is None:
            element = _read(text)
            if element is None:
                return None
            _ELEMENTS.put(text, element)
        found.append((text, element))
    return found


def _only_a_tag(text: str) -> bool:
    """`text` is one tag and whitespace."""
    stripped = text.strip()
    return stripped.startswith("<") and stripped.endswith(">") and stripped.count("<") == 1


def _read(text: str) -> Element | None:
    """The element `text` holds (None unless it is one element and whitespace)."""
    try:
        element = ET.fromstring(text)
    except ET.ParseError:
        return None
    meshes = (m.get("filename", "") for m in element.iter("mesh"))
    return Element(element.tag, element.get("name", ""),
                   tuple(dict.fromkeys(f for f in meshes if f)),
                   frozenset(e.get("name", "") for e in element.iter()
                             if e.tag in ("link", "joint")),
                   element.find("inertial") is not None, written(element))


def written(child: ET.Element) -> str:
    """`child` of <robot> as `ET.indent(root, space="  ")` then `ET.tostring(child)` write it,
    its tail left out (the same indentation as the whole root's at this level)."""
    child.tail = None
    ET.indent(child, space="  ", level=1)
    return "  " + ET.tostring(child, encoding="unicode")
