"""The part of a URDF that Pinocchio needs for the kinematics, and urdfdom's check of the rest.

Pinocchio adds every frame with a linear search over the frames it has (`existFrame`), so
building the model of a URDF with n links costs O(n^2): 20 MB of payload links took minutes.
Links that hang off the root through fixed joints only, with no movable joint below them
(payload, sensors, decoration), cannot change any wheel's geometry; they are left out of the
kinematic model. urdfdom still reads every element: the links left out are parsed in chunks
of CHUNK links on a stand-in root, so each chunk costs O(CHUNK^2) and all of them O(n).
Pruning is done only on a well-formed tree (unique names, one parent per link, one root):
anything else goes to urdfdom whole, which reports it.

A link's <collision> elements are not read by Pinocchio's model either (its URDF model
builder reads the links' names and inertials and the joints; collision geometry is
buildGeomFromUrdf's), and urdfdom reads each one by itself (parseCollision: its origin and
geometry, nothing of the document around it). So a part urdfdom has read without an error
once is given to Pinocchio without them (without_collisions): the same model, and the same
errors, since a collision read without an error before prints none again.
"""

from __future__ import annotations

import copy
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

CHUNK = 500  # links per urdfdom check of the links left out
STAND_IN = "mulinex_gen_stand_in_root"  # the root link of a chunk
_TOP_LEVEL = re.compile(r"\n <(?!/)")  # where serialised() cuts


def _tree(root: ET.Element) -> tuple[str, dict[str, list[ET.Element]]] | None:
    """(root link, link -> its child joints) of a well-formed tree, else None."""
    links = [e.get("name", "") for e in root.findall("link")]
    joints = root.findall("joint")
    names = set(links)
    if len(names) != len(links) or STAND_IN in names:
        return None
    children: dict[str, list[ET.Element]] = {}
    parented: set[str] = set()
    for joint in joints:
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            return None
        p, c = parent.get("link", ""), child.get("link", "")
        if p not in names or c not in names or c in parented:
            return None
        parented.add(c)
        children.setdefault(p, []).append(joint)
    roots = names - parented
    if len(roots) != 1 or len({j.get("name") for j in joints}) != len(joints):
        return None
    return roots.pop(), children


def _child(joint: ET.Element) -> str:
    child = joint.find("child")
    return "" if child is None else child.get("link", "")


def _needed(root_link: str, children: dict[str, list[ET.Element]],
            keep: frozenset[str]) -> set[str]:
    """Links with a movable joint or a kept link at or below them (iterative: chains of
    thousands of links must not hit the recursion limit)."""
    order, stack = [], [root_link]
    while stack:
        link = stack.pop()
        order.append(link)
        stack.extend(_child(j) for j in children.get(link, ()))
    needed: set[str] = set()
    for link in reversed(order):  # children before their parent
        below = children.get(link, ())
        if link in keep or any(j.get("type") != "fixed" or _child(j) in needed for j in below):
            needed.add(link)
    needed.add(root_link)
    return needed


def left_out(root: ET.Element, keep: Iterable[str] = ()) -> frozenset[str]:
    """The links the kinematic model of `root` can do without (and `keep` stays in)."""
    tree = _tree(root)
    if tree is None:
        return frozenset()
    root_link, children = tree
    needed = _needed(root_link, children, frozenset(keep))
    out: set[str] = set()
    stack = [root_link]
    # Only the fixed region around the root is pruned: below a movable joint every link stays
    # (the links fixed to a wheel are its meshes). There a fixed child that is not needed
    # goes with its subtree.
    while stack:
        link = stack.pop()
        for joint in children.get(link, ()):
            child = _child(joint)
            if joint.get("type") != "fixed":
                continue
            if child in needed:
                stack.append(child)
            else:
                out.add(child)
                out.update(_subtree(child, children))
    return frozenset(out)


def _subtree(link: str, children: dict[str, list[ET.Element]]) -> Iterator[str]:
    stack = [link]
    while stack:
        for joint in children.get(stack.pop(), ()):
            yield _child(joint)
            stack.append(_child(joint))


@dataclass(frozen=True)
class Serialised:
    """`root` as ET.tostring writes it, cut at its top-level elements (each with its tail),
    so the kinematic model and the chunks are assembled from the pieces without writing the
    elements again."""

    start: str  # `<robot name="...">` and root.text
    parts: tuple[str, ...]  # one per top-level element
    end: str

    @property
    def text(self) -> str:
        return self.start + "".join(self.parts) + self.end


def serialised(root: ET.Element) -> Serialised:
    """`root`, indented by ET.indent(space=" "), written once and cut where its top-level
    elements start: at "\n <" not followed by "/" (deeper ones are indented further, and
    text or attributes cannot hold a "<"). Text between the elements would shift the cuts:
    then each element is written alone (slower, same text)."""
    text = ET.tostring(root, encoding="unicode")
    cut = top_level(text, len(root))
    if cut is not None:
        return cut
    shell = ET.tostring(ET.Element(root.tag, root.attrib), encoding="unicode",
                        short_empty_elements=False)
    close = f"</{root.tag}>"
    return Serialised(shell.removesuffix(close) + (root.text or ""),
                      tuple(ET.tostring(e, encoding="unicode") for e in root), close)


def top_level(text: str, count: int) -> Serialised | None:
    """`text` (a <robot> ET.indent(space=" ") and ET.tostring wrote) cut where its `count`
    top-level elements start, at "\n <" not followed by "/"; None when it holds another number
    of such places. Each part is then "\n " and one element (its tail is the next part's start)
    only if no text but whitespace lies between the elements: the caller knows."""
    starts = [m.start() for m in _TOP_LEVEL.finditer(text)]
    end = text.rfind("\n</")
    if len(starts) != count or not starts or end <= starts[-1]:
        return None
    parts = tuple(text[a:b] for a, b in zip(starts, [*starts[1:], end], strict=True))
    return Serialised(text[:starts[0]], parts, text[end:])


def without_collisions(part: str) -> str:
    """A top-level element's part (urdf_canonical: "\\n " and the element written at depth 1)
    without the <collision> children of a <link>, written the same way; the part itself when
    it has none."""
    if "<collision" not in part:
        return part
    elem = ET.fromstring(part)
    gone = elem.findall("collision") if elem.tag == "link" else []
    if not gone:
        return part
    for collision in gone:
        elem.remove(collision)
    ET.indent(elem, space=" ", level=1)
    elem.tail = None
    return "\n " + ET.tostring(elem, encoding="unicode")


def kinematic_text(root: ET.Element, dropped: frozenset[str],
                   pieces: Serialised | None = None) -> str:
    """`root` serialised without the `dropped` links and the joints holding them."""
    pieces = pieces or serialised(root)
    if not dropped:
        return pieces.text
    return pieces.start + "".join(text for e, text in zip(root, pieces.parts, strict=True)
                                  if not _is_dropped(e, dropped)) + pieces.end


def _is_dropped(elem: ET.Element, dropped: frozenset[str]) -> bool:
    if elem.tag == "link":
        return elem.get("name", "") in dropped
    return elem.tag == "joint" and _child(elem) in dropped


def chunks(root: ET.Element, dropped: frozenset[str], pieces: Serialised) -> Iterator[str]:
    """URDF texts holding the `dropped` links (CHUNK at a time) with the joints holding them
    on a stand-in root, and the document's materials, for urdfdom to read."""
    text = dict(zip(map(id, root), pieces.parts, strict=True))
    materials = "".join(text[id(e)] for e in root if e.tag == "material")
    holder = {_child(j): j for j in root.findall("joint") if _child(j) in dropped}
    links = [e for e in root.findall("link") if e.get("name", "") in dropped]
    for start in range(0, len(links), CHUNK):
        part = links[start:start + CHUNK]
        inside = {e.get("name", "") for e in part}
        held = (_held(holder[link.get("name", "")], inside, text) for link in part)
        yield (pieces.start + materials + f'<link name="{STAND_IN}"/>'
               + "".join(text[id(e)] for e in part) + "".join(held) + pieces.end)


def _held(joint: ET.Element, inside: set[str], text: dict[int, str]) -> str:
    """`joint`, hung on the stand-in root when its parent link is in another chunk (written
    as a part is: the tree itself need not be indented)."""
    parent = joint.find("parent")
    if parent is not None and parent.get("link", "") in inside:
        return text[id(joint)]
    moved = copy.deepcopy(joint)
    moved_parent = moved.find("parent")
    assert moved_parent is not None  # _tree checked every joint has one
    moved_parent.set("link", STAND_IN)
    ET.indent(moved, space=" ", level=1)
    moved.tail = None
    return "\n " + ET.tostring(moved, encoding="unicode")
