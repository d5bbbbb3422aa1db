"""Every number of a URDF the tool reads, checked before anything computes with it.

A number must be written as a plain ASCII decimal (`float()` would also take `1_0` or
Arabic-Indic digits, which urdfdom refuses), be finite, and be physically possible: lengths,
radii and box sizes > 0, masses and limits' effort/velocity >= 0, inertia matrices positive
semi-definite, mesh scales non-zero, positions within MAX_COORDINATE. The checks return
located problems, all of them, so the model is only built from numbers that make sense.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterator

import numpy as np

from generator.source.load import printable
from generator.source.urdf_canonical import Known
from generator.source.urdf_xml import UrdfProblem, UrdfXml

# No part of a ros2_control robot is a kilometre from its parent link; beyond this, forward
# kinematics loses every digit of the wheel geometry (and 1e308 overflows to inf).
MAX_COORDINATE = 1e3  # [m]
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")
_NONFINITE = re.compile(r"[+-]?(?:nan|inf|infinity)\Z", re.IGNORECASE)
MOVABLE = ("revolute", "continuous", "prismatic")  # the joint types that move

Rule = Callable[[float], str | None]  # the problem with a finite value, or None


def shown(value: float) -> str:
    """A number in a message: `%.6g`, so 1e308 is not printed with 309 digits."""
    return f"{value:.6g}"


def _any(_: float) -> str | None:
    return None


def _position(x: float) -> str | None:
    if abs(x) > MAX_COORDINATE:
        return (f"{shown(x)} m is farther than {shown(MAX_COORDINATE)} m from the parent "
                "frame, which no part of a robot is; give positions in metres")
    return None


def _positive(what: str) -> Rule:
    def rule(x: float) -> str | None:
        return None if x > 0 else f"{shown(x)} is not a valid {what}; it must be > 0"
    return rule


def _not_negative(what: str) -> Rule:
    def rule(x: float) -> str | None:
        return None if x >= 0 else f"{shown(x)} is not a valid {what}; it must be >= 0"
    return rule


def _not_zero(x: float) -> str | None:
    return None if x != 0 else ("a mesh scale of 0 collapses the mesh to a plane or a point; "
                                "use 1 (or the unit conversion, e.g. 0.001 for millimetres)")


class _Checker:
    def __init__(self, doc: UrdfXml) -> None:
        self.doc = doc
        self.problems: list[UrdfProblem] = []
        self.owner = ""

    def problem(self, elem: ET.Element, path: str, message: str,
                attribute: str | None = None) -> None:
        value = elem.get(attribute) if attribute is not None else None
        self.problems.append(UrdfProblem(
            self.doc.mark(elem, attribute), path, message, element=self.owner,
            attribute=(attribute, value) if attribute is not None and value is not None
            else None))

    def numbers(self, elem: ET.Element | None, attr: str, path: str, counts: tuple[int, ...],
                rule: Rule = _any) -> list[float] | None:
        """The numbers of `elem`'s `attr` (None when absent or wrong, with a problem)."""
        if elem is None or elem.get(attr) is None:
            return None
        text = elem.get(attr, "")
        at = f"{path}.{attr}"
        parts = text.split()
        if len(parts) not in counts:
            want = " or ".join(str(n) for n in counts)
            self.problem(elem, at, f"{printable(text)[:60]!r} has {len(parts)} numbers, "
                         f"expected {want}; write {want} numbers separated by spaces", attr)
            return None
        values = []
        for part in parts:
            if _NONFINITE.match(part):
                self.problem(elem, at, f"{printable(part)[:40]} is not a finite number; write "
                             "a real value", attr)
                return None
            if not _NUMBER.match(part):
                self.problem(elem, at, f"{printable(part)[:40]!r} is not a number; write a "
                             "decimal number such as 0.05 or 5e-2", attr)
                return None
            value = float(part)
            if not math.isfinite(value):
                self.problem(elem, at, f"{printable(part)[:40]} is too large to be a number "
                             "(beyond 1.8e308); write a real value", attr)
                return None
            values.append(value)
        for value in values:
            bad = rule(value)
            if bad is not None:
                self.problem(elem, at, bad, attr)
                return None
        return values

    def origin(self, parent: ET.Element, path: str) -> None:
        for origin in parent.findall("origin"):
            self.numbers(origin, "xyz", f"{path}.origin", (3,), _position)
            self.numbers(origin, "rpy", f"{path}.origin", (3,))


def check(doc: UrdfXml, known: Known = None) -> list[UrdfProblem]:
    """The problems of every number in `doc`'s links and joints, in document order.
    `known`: the record of each top-level element (urdf_canonical), so an element found clean
    before (in this or an earlier URDF: the check of an element reads its own subtree only)
    is not checked again; only clean ones are marked so (a problem carries its position)."""
    c = _Checker(doc)
    assert known is None or len(known) == len(doc.root)
    for k, elem in enumerate(doc.root):
        record = known[k] if known is not None else None
        if record is not None and record.clean:
            continue
        found = len(c.problems)
        name = elem.get("name", "")
        c.owner = f"{elem.tag} {name}"
        if elem.tag == "link":
            _link(c, elem, f"link[{name}]")
        elif elem.tag == "joint":
            _joint(c, elem, f"joint[{name}]")
        if record is not None and len(c.problems) == found:
            record.clean = True
    return c.problems


_SHAPES: dict[str, tuple[tuple[str, tuple[int, ...], str], ...]] = {
    "box": (("size", (3,), "box size"),),
    "cylinder": (("radius", (1,), "radius"), ("length", (1,), "length")),
    "sphere": (("radius", (1,), "radius"),),
    "capsule": (("radius", (1,), "radius"), ("length", (1,), "length")),
}


def _link(c: _Checker, link: ET.Element, path: str) -> None:
    for inertial in link.findall("inertial"):
        at = f"{path}.inertial"
        c.origin(inertial, at)
        c.numbers(inertial.find("mass"), "value", f"{at}.mass", (1,), _not_negative("mass"))
        _inertia(c, inertial.find("inertia"), f"{at}.inertia")
    for role in ("visual", "collision"):
        for item in link.findall(role):
            c.origin(item, f"{path}.{role}")
            for geometry in item.findall("geometry"):
                _geometry(c, geometry, f"{path}.{role}.geometry")


def _geometry(c: _Checker, geometry: ET.Element, path: str) -> None:
    for shape in geometry:
        for attr, counts, what in _SHAPES.get(shape.tag, ()):
            c.numbers(shape, attr, f"{path}.{shape.tag}", counts, _positive(what))
        if shape.tag == "mesh":
            c.numbers(shape, "scale", f"{path}.mesh", (1, 3), _not_zero)


_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _inertia(c: _Checker, inertia: ET.Element | None, path: str) -> None:
    if inertia is None:
        return
    found = [c.numbers(inertia, attr, path, (1,)) for attr in _INERTIA]
    if any(v is None for v in found):
        return
    xx, xy, xz, yy, yz, zz = (v[0] for v in found if v is not None)
    if xy == xz == yz == 0.0 and min(xx, yy, zz) >= 0.0:
        return  # diagonal (most links): positive semi-definite, no eigenvalues needed
    matrix = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    scale = float(np.max(np.abs(matrix)))
    if scale == 0.0:
        return
    diagonal = {"ixx": xx, "iyy": yy, "izz": zz}
    negative = [name for name, v in diagonal.items() if v < 0]
    if negative:
        c.problem(inertia, f"{path}.{negative[0]}", f"{shown(diagonal[negative[0]])} is a "
                  "negative moment of inertia, which no body has; check its sign and unit",
                  negative[0])
        return
    smallest = float(np.linalg.eigvalsh(matrix / scale)[0]) * scale  # scaled: no overflow
    # Refused, though some vendor URDFs carry such matrices (TIAGo's casters in
    # example-robot-data): the generated mock and Gazebo URDFs pass them to a simulator.
    if smallest < -1e-9 * scale:
        c.problem(inertia, path, f"the inertia matrix is not positive semi-definite (smallest "
                  f"eigenvalue {shown(smallest)} kg m^2), which no body has (a simulator "
                  "refuses it); check the signs and units of ixx..izz")


def _joint(c: _Checker, joint: ET.Element, path: str) -> None:
    c.origin(joint, path)
    axis = joint.find("axis")
    values = c.numbers(axis, "xyz", f"{path}.axis", (3,))
    if axis is not None and values is not None and joint.get("type") in MOVABLE \
            and math.hypot(*values) < 1e-9:
        c.problem(axis, f"{path}.axis.xyz", "the axis is zero; give the direction the joint "
                  "moves along, e.g. 0 1 0", "xyz")
    limit = joint.find("limit")
    lower = c.numbers(limit, "lower", f"{path}.limit", (1,))
    upper = c.numbers(limit, "upper", f"{path}.limit", (1,))
    for attr in ("effort", "velocity"):
        c.numbers(limit, attr, f"{path}.limit", (1,), _not_negative(f"{attr} limit"))
    if limit is not None and lower is not None and upper is not None and lower[0] > upper[0]:
        c.problem(limit, f"{path}.limit", f"lower {shown(lower[0])} is above upper "
                  f"{shown(upper[0])}; swap them")
    dynamics = joint.find("dynamics")
    for attr in ("damping", "friction"):
        c.numbers(dynamics, attr, f"{path}.dynamics", (1,), _not_negative(attr))
    mimic = joint.find("mimic")
    for attr in ("multiplier", "offset"):
        c.numbers(mimic, attr, f"{path}.mimic", (1,))


def elements(doc: UrdfXml) -> Iterator[tuple[str, ET.Element]]:
    """(`link NAME` / `joint NAME`, element) of the robot's top-level links and joints."""
    for elem in doc.root:
        if elem.tag in ("link", "joint"):
            yield f"{elem.tag} {elem.get('name', '')}", elem
