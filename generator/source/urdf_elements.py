"""Top-level URDF elements kept across documents by their source bytes: a URDF that shares
most of its elements with one parsed before (a fleet's variants) is parsed where it differs.

The slice of a top-level element — from its start tag to the next element's — parses to the
same subtree in any document without a document type declaration (no default attributes;
urdf_xml refuses entity declarations and expat reads no namespaces). Slices are looked for
where xacro's layout starts the top-level elements (a line indented by two spaces). The text
without the slices kept before is parsed (the shell): when each slice left in it starts a child
of the root, and no other child is there, every place a kept slice was cut from lies between
two children of the root (or after its start tag), where an element followed by whitespace
is well-formed as in the document it was kept from; so the document is the shell with the
kept elements in their places, and well-formed as the shell is. Anything else — no slice
kept, a slice left that does not start a child of the root, a shell that is not well-formed,
a DTD — is parsed whole, as urdf_xml does.

Kept: the slices of the documents parsed whole (but the last element's, which the root's end
tag follows) whose element is followed by whitespace only, each with its subtree and where its
elements start in it; least recently used first, at most _KEPT.limit. A kept subtree is shared
by the trees it is put in: nothing changes it but its whitespace (ET.indent, writing the
canonical text, gives the same text whatever the whitespace was).
"""

from __future__ import annotations

import bisect
import itertools
import re
import xml.etree.ElementTree as ET

from generator.base.recent import Recent
from generator.source import urdf_xml
from generator.source.urdf_xml import UrdfXml

_Kept = tuple[ET.Element, tuple[tuple[ET.Element, int], ...]]  # subtree, (element, offset)
_KEPT: Recent[bytes, _Kept] = Recent(1024)
_TOP_LEVEL = re.compile(rb"\n  <(?![/!?])")  # where xacro starts a top-level element


def parse(text: str) -> UrdfXml:
    """urdf_xml.parse(text), with the elements kept before taken as they are."""
    data = text.encode("utf-8")
    doc = _reuse(text, data)
    if doc is None:
        doc = urdf_xml.parse(text)
        _keep(doc)
    return doc


def _reuse(text: str, data: bytes) -> UrdfXml | None:
    """`text` parsed as the shell around the slices kept before; None when that cannot be."""
    if not _KEPT or data.count(b"\n  <") > 4 * _KEPT.limit:
        return None  # nothing to find, or a URDF larger than what is kept (a payload)
    starts = [m.start() + 3 for m in _TOP_LEVEL.finditer(data)]
    if not starts:
        return None
    pieces = [data[:starts[0]]]
    left: list[tuple[int, int]] = []  # (shell offset, offset) of each slice left in the shell
    holders: list[tuple[int, int, _Kept]] = []  # (place among the root's children, offset, kept)
    at = len(pieces[0])
    taken: set[bytes] = set()
    for place, (a, b) in enumerate(itertools.pairwise(starts)):
        source = data[a:b]
        # A slice written twice is taken once: a subtree has one place (and offset) per tree.
        kept = _KEPT.get(source) if source not in taken else None
        if kept is None:
            pieces.append(source)
            left.append((at, a))
            at += len(source)
        else:
            taken.add(source)
            holders.append((place, a, kept))
    if not holders:
        return None
    pieces.append(data[starts[-1]:])
    left.append((at, starts[-1]))
    try:
        doc = urdf_xml.parse(b"".join(pieces).decode("utf-8"))
    except urdf_xml.XmlSyntaxError:
        return None
    root = doc.root
    children = list(root)
    if doc.dtd or [doc.offsets[elem] for elem in children] != [s for s, _ in left]:
        return None
    # Shell offsets to offsets in `data`: the prolog's are the same, a left slice's moved.
    begins = [s for s, _ in left]
    moved = [a - s for s, a in left]
    offsets = {}
    for elem, offset in doc.offsets.items():
        k = bisect.bisect_right(begins, offset)
        offsets[elem] = offset + (moved[k - 1] if k else 0)
    placed: list[ET.Element] = []
    pending = []
    parsed = iter(children)
    for place, start, (subtree, inside) in holders:
        placed.extend(itertools.islice(parsed, place - len(placed)))
        placed.append(subtree)
        offsets[subtree] = start  # the rest when a mark asks (UrdfXml.pending)
        pending.append((start, inside))
    placed.extend(parsed)
    root[:] = placed
    return UrdfXml(text, root, offsets, data, pending=pending)


def _keep(doc: UrdfXml) -> None:
    """Keep the slices of `doc`'s top-level elements that are followed by whitespace only."""
    root = doc.root
    if doc.dtd or not 1 < len(root) <= _KEPT.limit:
        return
    children = list(root)
    data = doc.data
    for elem, after in itertools.pairwise(children):
        start, end = doc.offsets[elem], doc.offsets[after]
        if (elem.tail or "").strip() or data[start - 3:start] != b"\n  " \
                or data[end - 3:end] != b"\n  ":
            continue  # not text between two places _reuse looks at
        inside = tuple((e, doc.offsets[e] - start) for e in elem.iter())
        source = data[start:end]
        _KEPT.put(source, (elem, inside))
