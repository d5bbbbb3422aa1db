"""URDF facts: joints, links, limits, axes and collision/visual shapes of the robot model.

The model is parsed with Pinocchio (the kinematics stage uses the same `pinocchio.Model`);
the attributes Pinocchio does not keep — the URDF joint type name, declared limits and
link shapes — are read from the same XML. Joints are always looked up by name.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

Vec3 = tuple[float, float, float]
MOVABLE = ("revolute", "continuous", "prismatic")


class UrdfParseError(Exception):
    """The URDF text is not a robot model Pinocchio accepts."""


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
    root_has_inertia: bool = False  # the root link has an <inertial> (KDL ignores it)

    def child_joints(self, link: str) -> list[JointFact]:
        return [j for j in self.joints.values() if j.parent == link]

    def subtree_joints(self, link: str) -> list[JointFact]:
        """Every joint below `link`, depth first in document order."""
        out: list[JointFact] = []
        for joint in self.child_joints(link):
            out.append(joint)
            out.extend(self.subtree_joints(joint.child))
        return out


def _floats(text: str | None, n: int, default: float = 0.0) -> tuple[float, ...]:
    if text is None:
        return (default,) * n
    parts = text.split()
    if len(parts) != n:
        raise UrdfParseError(f"expected {n} numbers, got {text!r}")
    try:
        return tuple(float(p) for p in parts)
    except ValueError as exc:
        raise UrdfParseError(f"expected numbers, got {text!r}") from exc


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
    if text is None:
        return None
    try:
        return float(text)
    except ValueError as exc:
        raise UrdfParseError(f"attribute {attr}={text!r} is not a number") from exc


def _joint(elem: ET.Element) -> JointFact:
    name = elem.get("name", "")
    jtype = elem.get("type", "")
    parent, child = elem.find("parent"), elem.find("child")
    if parent is None or child is None:
        raise UrdfParseError(f"joint {name!r} needs <parent> and <child>")
    axis_el = elem.find("axis")
    # URDF: an omitted <axis> means (1, 0, 0).
    axis = _vec3((axis_el.get("xyz") if axis_el is not None else None) or "1 0 0")
    norm = sum(a * a for a in axis) ** 0.5
    if jtype in MOVABLE and norm == 0.0:
        raise UrdfParseError(f"joint {name!r} has a zero axis")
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
    return JointFact(name, jtype, parent.get("link", ""), child.get("link", ""), unit, xyz, rpy,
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


def parse_urdf(xml: str) -> UrdfFacts:
    """Facts of a URDF document; raises UrdfParseError with the parser's message."""
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as exc:
        raise UrdfParseError(f"the URDF is not well-formed XML: {exc}") from exc
    if root.tag != "robot":
        raise UrdfParseError(f"the root element is <{root.tag}>, expected <robot>")
    # Comments (xacro's banner names the input path) and whitespace are not the model: the
    # canonical text is what is hashed and given to Pinocchio, so equal models compare equal.
    ET.indent(root, space="")
    xml = ET.tostring(root, encoding="unicode")
    pinocchio_model(xml)  # the authoritative parse: refuses what Pinocchio cannot model
    links = {e.get("name", ""): LinkFact(e.get("name", ""), _shapes(e)) for e in root.iter("link")}
    joints = {j.name: j for j in (_joint(e) for e in root.findall("joint"))}
    children = {j.child for j in joints.values()}
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        raise UrdfParseError(f"the URDF must have exactly one root link, found {roots}")
    inertia = any(e.get("name") == roots[0] and e.find("inertial") is not None
                  for e in root.findall("link"))
    return UrdfFacts(root.get("name", ""), roots[0], joints, links,
                     hashlib.sha256(xml.encode()).hexdigest(), xml, inertia)


@contextlib.contextmanager
def _captured_stderr_fd() -> Iterator[list[str]]:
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


@lru_cache(maxsize=64)
def pinocchio_model(xml: str) -> Any:
    """The Pinocchio model of `xml`, cached per text (loading is the expensive part).
    urdfdom's own error lines are quoted in the exception instead of leaking to stderr."""
    import pinocchio as pin

    with _captured_stderr_fd() as printed:
        try:
            return pin.buildModelFromXML(xml)
        except (RuntimeError, ValueError) as exc:
            failure: Exception = exc
    causes = "; ".join(line.removeprefix("Error:").strip() for line in printed
                       if "rror" in line)
    raise UrdfParseError(f"Pinocchio cannot load the URDF: {causes or failure}") from failure
