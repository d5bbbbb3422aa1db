"""The canonical text of a URDF: what is hashed into the outputs and given to Pinocchio.

It is the document as ET.indent(space=" ") and ET.tostring write it, without comments and
processing instructions (urdf_xml drops them), so equal models compare equal whatever their
layout. It is cut where its top-level elements start (urdf_prune.Serialised): each part is
"\\n " and one element, written at depth 1 — a function of that element's own source text
alone, since expat reads no namespaces, urdf_xml refuses entity declarations, and without a
document type declaration no attribute has a default. So the parts of the elements a fleet's
URDFs have in common are written once: kept by the element's source bytes (from its start tag
to the next element's), least recently used first, at most _PARTS.limit.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from generator.base.recent import Recent
from generator.source import urdf_prune
from generator.source.urdf_xml import UrdfXml

_PARTS: Recent[bytes, str] = Recent(1024)


def canonical(doc: UrdfXml) -> urdf_prune.Serialised:
    """`doc`'s canonical text, cut at its top-level elements. The elements whose part was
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
            return urdf_prune.serialised(root)  # text between the elements: written apart
        if sources is not None:
            for source, part in zip(sources, cut.parts, strict=True):
                _PARTS.put(source, part)
        return cut
    parts = []
    for elem, source, known in zip(root, sources, kept, strict=True):
        part = _PARTS.put(source, _written(elem)) if known is None else known
        parts.append(part)
    shell = ET.tostring(ET.Element(root.tag, root.attrib), encoding="unicode",
                        short_empty_elements=False)
    close = f"</{root.tag}>"
    return urdf_prune.Serialised(shell.removesuffix(close), tuple(parts), "\n" + close)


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
