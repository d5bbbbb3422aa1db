"""URDF facts: joints, links, limits, axes and collision/visual shapes of the robot model.

The model is parsed with Pinocchio (the kinematics stage uses the same `pinocchio.Model`);
the attributes Pinocchio does not keep — the URDF joint type name, declared limits and
link shapes — are read from the same XML. Joints are always looked up by name.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
import re
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Any, TypeVar

from generator.base.diagnostics import Diagnostic, Mark, Severity
from generator.base.errors import MulinexError
from generator.source import urdf_canonical, urdf_elements, urdf_prune, urdf_values, urdf_xml
from generator.source.load import paused_gc
from generator.source.urdf_location import UrdfSource
from generator.source.urdf_values import MOVABLE
from generator.source.urdf_xml import UrdfProblem, UrdfXml

Vec3 = tuple[float, float, float]
_F = TypeVar("_F")


class UrdfParseError(MulinexError):
    """The URDF text is not a robot model Pinocchio accepts; `problems` locates each reason
    in the text that was parsed."""

    def __init__(self, problems: Sequence[UrdfProblem]) -> None:
        super().__init__("; ".join(f"line {p.mark.line}: {p.message}" for p in problems))
        self.problems = tuple(problems)


@dataclass(frozen=True)
class Limits:
    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None


@dataclass(frozen=True)
class JointFact:
    name: str
    type: str  # revolute | continuous | prismatic | fixed | floating | planar
    parent: str
    child: str
    axis: Vec3  # unit vector in the joint frame
    xyz: Vec3
    rpy: Vec3
    limits: Limits | None
    mimic: str | None

    @property
    def movable(self) -> bool:
        return self.type in MOVABLE

    @property
    def bounded(self) -> bool:
        """Has finite position limits (a revolute joint without limits spins like a wheel)."""
        lim = self.limits
        return (
            self.type in ("revolute", "prismatic")
            and lim is not None
            and lim.lower is not None
            and lim.upper is not None
            and lim.lower < lim.upper
        )


@dataclass(frozen=True)
class Shape:
    kind: str  # cylinder | sphere | box | mesh
    role: str  # collision | visual
    radius: float | None
    length: float | None
    xyz: Vec3
    rpy: Vec3
    mesh: str | None = None  # <mesh filename>, as written (package://, file://, a path)
    scale: Vec3 = (1.0, 1.0, 1.0)  # <mesh scale>


@dataclass(frozen=True)
class LinkFact:
    name: str
    shapes: tuple[Shape, ...]


@dataclass(frozen=True)
class UrdfFacts:
    robot_name: str
    root_link: str
    joints: Mapping[str, JointFact]
    links: Mapping[str, LinkFact]
    xml_sha256: str
    xml: str = field(default="", repr=False, compare=False)
    # Where each `link NAME` / `joint NAME` element starts in the text that was parsed.
    marks: Mapping[str, Mark] = field(default_factory=dict, repr=False, compare=False)
    source: UrdfSource = field(default=UrdfSource(Path("robot.urdf")), repr=False,
                               compare=False)
    root_has_inertia: bool = False  # the root link has an <inertial> (KDL ignores it)
    # `xml` without the links no kinematics needs (urdf_prune) and without the collisions
    # urdfdom accepted before (urdf_prune.without_collisions): what Pinocchio is given; and
    # the links left out.
    pruned_xml: str = field(default="", repr=False, compare=False)
    pruned: frozenset[str] = field(default=frozenset(), repr=False, compare=False)

    def kinematic_xml(self, *keep: str) -> str:
        """The URDF text to build Pinocchio's model from, with the links `keep` in it."""
        if not self.pruned_xml:
            return self.xml
        if not self.pruned.intersection(keep):
            return self.pruned_xml
        root = ET.fromstring(self.xml)
        return urdf_prune.kinematic_text(root, urdf_prune.left_out(root, keep))

    def located(self, key: str, path: str, message: str,
                severity: Severity = Severity.ERROR) -> Diagnostic:
        """A diagnostic at the element `key` (`link NAME` / `joint NAME`) of the URDF."""
        return self.source.diagnostic(UrdfProblem(self.marks.get(key, Mark(1, 1)), path,
                                                  message, severity, element=key))

    @cached_property
    def _children(self) -> dict[str, list[JointFact]]:
        out: dict[str, list[JointFact]] = {}
        for joint in self.joints.values():
            out.setdefault(joint.parent, []).append(joint)
        return out

    def child_joints(self, link: str) -> list[JointFact]:
        return list(self._children.get(link, ()))

    def subtree_joints(self, link: str) -> list[JointFact]:
        """Every joint below `link`, depth first in document order."""
        out: list[JointFact] = []
        for joint in self.child_joints(link):
            out.append(joint)
            out.extend(self.subtree_joints(joint.child))
        return out


# The readers below run after urdf_values.check and urdfdom accepted the text: every number
# is well-formed and finite, every joint has its parent and child.


def _floats(text: str | None, n: int, default: float = 0.0) -> tuple[float, ...]:
    if text is None:
        return (default,) * n
    return tuple(float(p) for p in text.split())


def _vec3(text: str | None, default: float = 0.0) -> Vec3:
    x, y, z = _floats(text, 3, default)
    return (x, y, z)


def _origin(elem: ET.Element) -> tuple[Vec3, Vec3]:
    origin = elem.find("origin")
    if origin is None:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    return _vec3(origin.get("xyz")), _vec3(origin.get("rpy"))


def _opt_float(elem: ET.Element, attr: str) -> float | None:
    text = elem.get(attr)
    return None if text is None else float(text)


def _joint(elem: ET.Element) -> JointFact:
    name = elem.get("name", "")
    jtype = elem.get("type", "")
    parent, child = elem.find("parent"), elem.find("child")
    axis_el = elem.find("axis")
    # URDF: an omitted <axis> means (1, 0, 0).
    axis = _vec3((axis_el.get("xyz") if axis_el is not None else None) or "1 0 0")
    norm = math.hypot(*axis)
    unit = (axis[0] / norm, axis[1] / norm, axis[2] / norm) if norm else axis
    lim_el = elem.find("limit")
    limits = None
    if lim_el is not None:
        limits = Limits(_opt_float(lim_el, "lower"), _opt_float(lim_el, "upper"),
                        _opt_float(lim_el, "effort"), _opt_float(lim_el, "velocity"))
        if jtype in ("revolute", "prismatic"):
            # URDF: omitted lower/upper default to 0.
            limits = Limits(limits.lower or 0.0, limits.upper or 0.0, limits.effort,
                            limits.velocity)
    mimic = elem.find("mimic")
    xyz, rpy = _origin(elem)
    return JointFact(name, jtype, "" if parent is None else parent.get("link", ""),
                     "" if child is None else child.get("link", ""), unit, xyz, rpy,
                     limits, mimic.get("joint") if mimic is not None else None)


def _scale(text: str | None) -> Vec3:
    """A mesh scale; one number (written by some exporters) scales all three axes."""
    if text is not None and len(text.split()) == 1:
        x = _floats(text, 1)[0]
        return (x, x, x)
    return _vec3(text, 1.0)


def _shapes(link: ET.Element) -> tuple[Shape, ...]:
    out: list[Shape] = []
    for role in ("collision", "visual"):
        for item in link.findall(role):
            geom = item.find("geometry")
            if geom is None:
                continue
            xyz, rpy = _origin(item)
            for kind in ("cylinder", "sphere", "box", "mesh"):
                g = geom.find(kind)
                if g is not None:
                    mesh = g.get("filename") if kind == "mesh" else None
                    scale = _scale(g.get("scale")) if kind == "mesh" else (1.0, 1.0, 1.0)
                    out.append(Shape(kind, role, _opt_float(g, "radius"), _opt_float(g, "length"),
                                     xyz, rpy, mesh, scale))
    return tuple(out)


def _link(elem: ET.Element) -> LinkFact:
    return LinkFact(elem.get("name", ""), _shapes(elem))


def _fact(record: urdf_canonical.Part | None, elem: ET.Element,
          read: Callable[[ET.Element], _F]) -> _F:
    """`read(elem)`, kept in the record of `elem` when it is a top-level element that has one
    (a function of its source bytes: a fleet's URDFs share those of the elements they have in
    common). A record is of one element, so of one tag: one `read` ever asks it."""
    if record is None:
        return read(elem)
    if record.fact is None:
        record.fact = read(elem)
    return record.fact  # type: ignore[return-value]


def _problem(doc: UrdfXml, elem: ET.Element, message: str) -> UrdfParseError:
    name = elem.get("name")
    path = f"{elem.tag}[{name}]" if name is not None else elem.tag
    return UrdfParseError([UrdfProblem(doc.mark(elem), path, message,
                                       element=f"{elem.tag} {name or ''}")])


def _single_root(doc: UrdfXml, links: Mapping[str, LinkFact],
                 joints: Mapping[str, JointFact]) -> str:
    children = {j.child for j in joints.values()}
    roots = [name for name in links if name not in children]
    if len(roots) == 1:
        return roots[0]
    if not roots:
        raise _problem(doc, doc.root, "the URDF has no root link (every link is the child of a "
                       "joint); remove the joint that closes the loop")
    second = next(e for e in doc.root.findall("link") if e.get("name") == roots[1])
    raise _problem(doc, second, f"link {roots[1]!r} is a second root link besides "
                   f"{roots[0]!r} (no joint has it as child); connect it with a joint")


def parse_urdf(xml: str, source: UrdfSource | None = None) -> UrdfFacts:
    """Facts of a URDF document; UrdfParseError with every problem located in `xml`: XML
    syntax, implausible numbers, and whatever urdfdom (Pinocchio's parser) refuses or drops."""
    with paused_gc():
        return _parse_urdf(xml, source)


def _parse_urdf(xml: str, source: UrdfSource | None) -> UrdfFacts:
    try:
        doc = urdf_elements.parse(xml)
    except urdf_xml.XmlSyntaxError as exc:
        raise UrdfParseError([UrdfProblem(exc.mark, "", f"the URDF is not well-formed XML: "
                                          f"{exc}; fix the XML")]) from exc
    root = doc.root
    if root.tag != "robot":
        raise _problem(doc, root, f"the root element is <{root.tag}>, expected <robot>; "
                       "a URDF is a <robot name=...> element")
    # Comments (xacro's banner names the input path) and whitespace are not the model: the
    # canonical text is what is hashed and given to Pinocchio, so equal models compare equal.
    # Written before the numbers are checked (the check reads no text) so that each element's
    # text can key what is known of it.
    pieces, known = urdf_canonical.canonical(doc)
    problems = urdf_values.check(doc, known)
    if problems:
        raise UrdfParseError(problems)
    marks = urdf_xml.Marks(doc, urdf_values.elements(doc))
    canonical = pieces.text
    dropped = urdf_prune.left_out(root)
    bare = _bare(pieces, known)
    kinematic = urdf_prune.kinematic_text(root, dropped, bare) \
        if dropped or bare is not pieces else canonical
    model, printed = _load_model(kinematic)
    for chunk in urdf_prune.chunks(root, dropped, pieces):
        part, lines = _build(chunk)
        model, printed = (model if part is not None else None), printed + lines
    refused = _urdfdom_problems(doc, printed)
    if refused or model is None:
        raise UrdfParseError(refused or [UrdfProblem(doc.mark(root), "robot", "Pinocchio "
                                                     "cannot load the URDF")])
    # No refusal: urdfdom printed no error line, having read every part (the kinematic text
    # or a chunk) that is not yet bare in full.
    for part in known or ():
        if part.bare is None:
            part.bare = urdf_prune.without_collisions(part.text)
    record = dict(zip(root, known, strict=True)) if known is not None else {}
    links = {e.get("name", ""): _fact(record.get(e), e, _link) for e in root.iter("link")}
    joints = {j.name: j for j in (_fact(record.get(e), e, _joint) for e in root.findall("joint"))}
    root_link = _single_root(doc, links, joints)
    inertia = any(e.get("name") == root_link and e.find("inertial") is not None
                  for e in root.findall("link"))
    return UrdfFacts(root.get("name", ""), root_link, joints, links,
                     hashlib.sha256(canonical.encode()).hexdigest(), canonical, marks,
                     source or UrdfSource(Path("robot.urdf")), inertia, kinematic, dropped)


def _bare(pieces: urdf_prune.Serialised, known: urdf_canonical.Known) -> urdf_prune.Serialised:
    """`pieces` with each part that urdfdom accepted before without its collisions
    (urdf_prune.without_collisions); `pieces` itself when that changes no part."""
    if known is None:
        return pieces
    parts = tuple(r.text if r.bare is None else r.bare for r in known)
    if all(a is b for a, b in zip(parts, pieces.parts, strict=True)):
        return pieces
    return urdf_prune.Serialised(pieces.start, parts, pieces.end)


_NAMED = re.compile(r"\b(link|joint)\s*\[([^\]]*)\]", re.IGNORECASE)
_PARTS = ("inertial", "visual", "collision", "limit", "origin", "axis", "mimic", "dynamics")


def _urdfdom_problems(doc: UrdfXml, printed: Sequence[str]) -> list[UrdfProblem]:
    """urdfdom's `Error:` lines as problems at the element they name (`Link [base_link]`);
    unnamed lines before a named one are its details, after the last one its consequences."""
    found: list[UrdfProblem] = []
    details: list[str] = []
    named_elems: dict[tuple[str, str], ET.Element] = {}
    for elem in doc.root:
        named_elems.setdefault((elem.tag, elem.get("name", "")), elem)
    for line in printed:
        if not line.startswith("Error:"):
            continue  # urdfdom's "at line N in link.cpp" continuation lines name its sources
        text = " ".join(line.removeprefix("Error:").split())
        named = _NAMED.search(text)
        if named is None:
            details.append(text)
            continue
        kind, name = named.group(1).lower(), named.group(2)
        elem = named_elems.get((kind, name), doc.root)
        part = next((p for p in _PARTS if p in text.lower() and elem.find(p) is not None), None)
        at = elem.find(part) if part is not None else None
        cause = "; ".join([*details, text])
        found.append(UrdfProblem(doc.mark(at if at is not None else elem),
                                 f"{kind}[{name}]" + (f".{part}" if part else ""),
                                 f"urdfdom cannot read it ({cause}), so Pinocchio's model would "
                                 "lack it; fix the element", element=f"{kind} {name}"))
        details = []
    if details and not found:
        found.append(UrdfProblem(doc.mark(doc.root), "robot", f"urdfdom cannot read the URDF "
                                 f"({'; '.join(details)}); fix it"))
    return found


@contextlib.contextmanager
def captured_stderr_fd() -> Iterator[list[str]]:
    """Collect what C++ code (urdfdom) writes to file descriptor 2 while inside."""
    lines: list[str] = []
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield lines
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            text = sink.read().decode("utf-8", "replace")
            lines.extend(line.strip() for line in text.splitlines() if line.strip())


@lru_cache(maxsize=8)
def _load_model(xml: str) -> tuple[Any, tuple[str, ...]]:
    """`_build`, cached per text (loading is the expensive part)."""
    return _build(xml)


def _build(xml: str) -> tuple[Any, tuple[str, ...]]:
    """The Pinocchio model of `xml` (None when refused) and the lines urdfdom printed;
    nothing leaks to stderr."""
    import pinocchio as pin

    with captured_stderr_fd() as printed:
        try:
            model = pin.buildModelFromXML(xml)
        except (RuntimeError, ValueError):
            model = None
    return model, tuple(printed)


def pinocchio_model(xml: str) -> Any:
    """The Pinocchio model of a URDF `parse_urdf` accepted."""
    model, printed = _load_model(xml)
    if model is None:
        causes = "; ".join(line.removeprefix("Error:").strip() for line in printed
                           if "rror" in line)
        raise UrdfParseError([UrdfProblem(Mark(1, 1), "robot", "Pinocchio cannot load the "
                                          f"URDF: {causes or 'no reason given'}")])
    return model
