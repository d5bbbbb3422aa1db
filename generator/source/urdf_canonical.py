"""The canonical text of a URDF: what is hashed into the outputs and given to Pinocchio.

It is the document as ET.indent(space=" ") and ET.tostring write it, without comments and
processing instructions (urdf_xml drops them), so equal models compare equal whatever their
layout. It is cut where its top-level elements start (urdf_prune.Serialised): each part is
"\\n " and one element, written at depth 1 — a function of that element's own source text
alone, since expat reads no namespaces, urdf_xml refuses entity declarations, and without a
document type declaration no attribute has a default. So the parts of the elements a fleet's
URDFs have in common are written once: kept by the element's source bytes (from its start tag
to the next element's), least recently used first, at most _PARTS.limit. Each kept part is
the record of its element: what later stages find of the element alone, a function of the same
bytes, is kept in it too (its numbers found clean by urdf_values, its facts read by urdf, the
part urdf gives Pinocchio once urdfdom accepted the whole), so a variant looks each element up
once.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

from generator.base.recent import Recent
from generator.source import urdf_prune
from generator.source.urdf_xml import UrdfXml


@dataclass(eq=False)
class Part:
    """A top-level element's part, and what was found of the element from it alone."""

    text: str
    clean: bool = False  # urdf_values.check found no problem in its numbers
    fact: object = None  # urdf's LinkFact / JointFact of it, once read
    # The part without what Pinocchio's model does not read (urdf_prune.without_collisions),
    # once urdfdom read the whole part without an error.
    bare: str | None = None


_PARTS: Recent[bytes, Part] = Recent(1024)
Known = tuple[Part, ...] | None  # one record per top-level element; None: not kept


def canonical(doc: UrdfXml) -> tuple[urdf_prune.Serialised, Known]:
    """`doc`'s canonical text, cut at its top-level elements, and the record of each element
    (None when its part is not a function of its source bytes). The elements whose part was
    kept are left as parsed (not indented): the tree is not the text."""
    root = doc.root
    sources = _sources(doc)
    kept = [_PARTS.get(source) for source in sources] if sources is not None else []
    if sources is None or 2 * kept.count(None) > len(kept):
        # Mostly new elements (or none kept): the whole tree written at once is faster.
        ET.indent(root, space=" ")
        text = ET.tostring(root, encoding="unicode")
        cut = urdf_prune.top_level(text, len(root))
        if cut is None:
            return urdf_prune.serialised(root), None  # text between the elements
        if sources is None:
            return cut, None
        # A record kept before has this very text (the part is a function of the source).
        return cut, tuple(_PARTS.put(source, Part(part)) if known is None else known
                          for source, part, known in zip(sources, cut.parts, kept, strict=True))
    records = tuple(_PARTS.put(source, Part(_written(elem))) if known is None else known
                    for elem, source, known in zip(root, sources, kept, strict=True))
    shell = ET.tostring(ET.Element(root.tag, root.attrib), encoding="unicode",
                        short_empty_elements=False)
    close = f"</{root.tag}>"
    return urdf_prune.Serialised(shell.removesuffix(close), tuple(r.text for r in records),
                                 "\n" + close), records


def _sources(doc: UrdfXml) -> list[bytes] | None:
    """The source bytes of each top-level element (the last one's run to the end of the
    text); None when its part is not a function of them alone, or need not be kept: a
    document type declaration (default attributes), text between the elements (it stays in
    the canonical text), no elements, or more than _PARTS holds (which would push each other
    out before the next URDF)."""
    root = doc.root
    if doc.dtd or not 0 < len(root) <= _PARTS.limit or (root.text or "").strip() \
            or any((elem.tail or "").strip() for elem in root):
        return None
    starts = [doc.offsets[elem] for elem in root]
    data = doc.data
    return [data[a:b] for a, b in zip(starts, [*starts[1:], len(data)], strict=True)]


def _written(elem: ET.Element) -> str:
    """The part of top-level element `elem`: exactly what indenting and writing the whole
    tree gives at its place (ET.indent at level 1 indents its subtree the same way)."""
    ET.indent(elem, space=" ", level=1)
    tail, elem.tail = elem.tail, None
    try:
        return "\n " + ET.tostring(elem, encoding="unicode")
    finally:
        elem.tail = tail
