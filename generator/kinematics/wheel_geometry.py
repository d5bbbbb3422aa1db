"""Wheel geometry read from the URDF with Pinocchio, in the base_link frame.

For every wheel: centre, ground contact point, signed spin axis, rolling direction, radius
(from a cylinder/sphere, from modelled rollers, from the meshes of the wheel and its rollers,
or declared) and — for mecanum wheels with modelled rollers — the axis of the roller touching
the ground. The contact point is the lowest point of the wheel circle along the ground
normal: centre - up * radius, `up` the base's z made perpendicular to the spin axis. Legged
robots are evaluated at their nominal posture. Joints are looked up by name; Pinocchio's
joint order and its nq = 2 encoding of continuous joints never leak out of this module.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from generator.base.errors import MulinexError
from generator.base.recent import Recent
from generator.kinematics.wheel_extent import MeshPart, mesh_extent, mesh_parts, roller_centre
from generator.model.robot import Robot, Wheel
from generator.source.meshes import MeshFiles
from generator.source.urdf import JointFact, Shape, UrdfFacts, pinocchio_model

Vec3 = tuple[float, float, float]
ALIGNED = 0.99  # |cos| above which a cylinder counts as coaxial with a joint axis


@dataclass(frozen=True)
class Rollers:
    count: int
    contact_joint: str  # the roller touching the ground at the evaluated wheel angle
    contact_axis: Vec3  # its axis, projected on the ground plane and normalised
    radius: float | None  # outer wheel radius from roller centre distance + roller radius
    roller_radius: float | None = None  # of the rollers themselves (largest), when known


@dataclass(frozen=True)
class WheelGeometry:
    wheel: Wheel
    center: Vec3
    contact: Vec3  # centre - up * radius (the centre itself while the radius is unknown)
    axis: Vec3  # signed spin axis of the joint
    rolling: Vec3  # contact velocity direction for a positive joint rate: axis x up
    radius: float | None  # from the URDF, None when it has no usable shape
    # "cylinder collision", "modelled rollers", "mesh: roller_1.STL x10", or "none"
    radius_source: str
    rollers: Rollers | None
    up: Vec3 = (0.0, 0.0, 1.0)  # from the contact point towards the centre, unit
    problems: tuple[tuple[str, str], ...] = ()  # (link, mesh file problem): warnings
    # The radius does not come from where this wheel's URDF would normally give it (its
    # rollers): both sources and the change, for a warning.
    fallback: str = ""

    @property
    def sign(self) -> int:
        """+1 when a positive joint rate drives the wheel forward (+x), else -1."""
        return 1 if self.rolling[0] >= 0.0 else -1


def contact_point(center: Vec3, up: Vec3, radius: float) -> Vec3:
    """The lowest point of a wheel circle of `radius` about `center` along the ground normal."""
    return _vec(np.asarray(center) - np.asarray(up) * radius)


def with_radius(g: WheelGeometry, radius: float) -> WheelGeometry:
    """`g` touching the ground at `radius` when the URDF gave it none (a declared radius).
    A measured radius is the URDF's truth and is kept."""
    if g.radius is not None:
        return g
    return dataclasses.replace(g, contact=contact_point(g.center, g.up, radius))


# What can be a wheel of a Mulinex-class robot: beyond the hard bounds it cannot (the IK
# would use it as is), beyond the typical range it is probably a unit mistake.
WHEEL_RADIUS_TYPICAL = (0.01, 0.5)  # [m]
WHEEL_RADIUS_MAX = 2.0  # [m]
WHEEL_DISTANCE_TYPICAL = 5.0  # [m] of the wheel centre from base_link
WHEEL_DISTANCE_MAX = 50.0  # [m]


def implausible(g: WheelGeometry) -> Iterator[tuple[bool, str]]:
    """(is an error, message) for a wheel radius or position that cannot be (error) or is
    unlikely to be (warning) a wheel's."""
    low, high = WHEEL_RADIUS_TYPICAL
    if g.radius is not None and (g.radius > WHEEL_RADIUS_MAX or g.radius < low / 10):
        yield True, (f"its radius {g.radius:.6g} m ({g.radius_source}) cannot be a wheel's "
                     f"(between {low / 10:g} and {WHEEL_RADIUS_MAX:g} m); fix the shape or its "
                     "units, or declare wheels.radius")
    elif g.radius is not None and not low <= g.radius <= high:
        yield False, (f"its radius {g.radius:.6g} m ({g.radius_source}) is outside the typical "
                      f"{low:g}..{high:g} m of a wheel; check the units")
    distance = math.dist(g.center, (0.0, 0.0, 0.0))
    if distance > WHEEL_DISTANCE_MAX:
        yield True, (f"its centre is {distance:.6g} m from base_link, farther than "
                     f"{WHEEL_DISTANCE_MAX:g} m, which no wheel is; fix the joint origins")
    elif distance > WHEEL_DISTANCE_TYPICAL:
        yield False, (f"its centre is {distance:.6g} m from base_link, beyond the typical "
                      f"{WHEEL_DISTANCE_TYPICAL:g} m; check the units of the joint origins")


class GeometryError(MulinexError):
    """The URDF cannot give the wheel geometry (e.g. a vertical wheel axis)."""


def _vec(a: Any) -> Vec3:
    """Rounded to 1e-12: generated files must not carry last-bit noise of the computation."""
    return (round(float(a[0]), 12) + 0.0, round(float(a[1]), 12) + 0.0,
            round(float(a[2]), 12) + 0.0)


def norm(v: Any) -> float:
    """np.linalg.norm of a vector: the square root of its dot product with itself, as numpy
    computes it (the same numbers), without its argument handling."""
    a = np.asarray(v, dtype=float).ravel()
    return math.sqrt(float(a.dot(a)))


def _unit(v: np.ndarray) -> np.ndarray:
    n = norm(v)
    if n < 1e-12:
        raise GeometryError("a zero-length direction")
    return np.asarray(v / n)


def nominal_posture(robot: Robot) -> dict[str, float]:
    """Joint positions for the geometry (see Robot.nominal_posture)."""
    return robot.nominal_posture


def set_joint(model: Any, q: np.ndarray, joint: str, value: float) -> None:
    """Put joint `joint` of a Pinocchio model at `value` in configuration `q` (by name)."""
    jid = model.getJointId(joint)
    if jid >= model.njoints:
        return  # fixed joints are frames, not configuration
    jmodel = model.joints[jid]
    if jmodel.nq == 2:  # continuous joints are (cos, sin)
        q[jmodel.idx_q] = math.cos(value)
        q[jmodel.idx_q + 1] = math.sin(value)
    else:
        q[jmodel.idx_q] = value


# --------------------------------------------------------------------------- Pinocchio Data

DATA_KEPT = 4  # Data kept between robots, by model structure
_free_data: Recent[tuple[Any, ...], Any] = Recent(DATA_KEPT)
STRUCTURES_KEPT = 8  # the structure keys of the last models looked at (as many as models kept)
_structures: Recent[int, tuple[Any, tuple[Any, ...]]] = Recent(STRUCTURES_KEPT)
_UNKNOWN: Any = object()


def _structure(model: Any) -> tuple[Any, ...] | None:
    """What a Pinocchio Data's layout depends on: sizes, the tree, each joint's type and
    indices (and the two numbers Data copies, gravity and armature, that no algorithm here
    reads). None for mimic or composite joints: not shared."""
    joints = tuple((j.shortname(), j.idx_q, j.idx_v, j.nq, j.nv) for j in model.joints)
    if any("Mimic" in j[0] or "Composite" in j[0] for j in joints):
        return None
    return (model.nq, model.nv, model.njoints, model.nframes, tuple(model.parents), joints,
            tuple(model.gravity.vector.tolist()), tuple(model.armature.tolist()))


def _sizes(model: Any) -> tuple[int, int, int, int]:
    """The sizes every joint or frame added to a model changes."""
    return model.nq, model.nv, model.njoints, model.nframes


def structure(model: Any) -> tuple[Any, ...] | None:
    """`_structure(model)`, remembered for this very model object (the fixed-base model of a
    URDF is measured, then its free flyer is made from it): reading every joint through the
    bindings costs more than the forward kinematics. Kept with the model, an entry is used
    only for the same object whose sizes (`_sizes`, the key's first four) are unchanged."""
    found = _structures.get(id(model))
    if found is not None and found[0] is model and found[1][:4] == _sizes(model):
        return found[1]
    key = _structure(model)
    if key is not None:
        _structures.put(id(model), (model, key))
    return key


def take_data(model: Any, key: Any = _UNKNOWN) -> tuple[Any, tuple[Any, ...] | None]:
    """(a Data for `model`, its key for `give_data`). Making a Data costs more than the
    forward kinematics that use it (its second-order tensors are nv^3: megabytes, page
    faults), and variants of one robot have models of one structure: a Data given back for
    a model of the same structure is taken again. It is scratch: forward kinematics, frame
    placements and frame Jacobians rewrite everything they read from q and the model.
    `key`: the model's structure when known without reading it (`free_flyer_structure`)."""
    if key is _UNKNOWN:
        key = structure(model)
    data = _free_data.take(key) if key is not None else None
    if data is None or not model.check(data):
        data = model.createData()
    return data, key


def give_data(key: tuple[Any, ...] | None, data: Any) -> None:
    """`data` (from take_data) free for the next model of its structure; nobody may use it."""
    if key is not None:
        _free_data.put(key, data)


class _Evaluator:
    """Pinocchio model + data at one configuration, answering questions in base_link.

    One Data serves every configuration: forward kinematics and the frame placements rewrite
    all of it from q, and making a Data (an allocation per joint and frame) costs more than
    both."""

    def __init__(self, facts: UrdfFacts, base_link: str, posture: Mapping[str, float]) -> None:
        import pinocchio as pin

        self.pin = pin
        self.facts = facts
        self.posture = posture
        self.model = pinocchio_model(facts.kinematic_xml(base_link))
        self.data, self._key = take_data(self.model)
        self.base_frame = self.model.getFrameId(base_link, pin.FrameType.BODY)
        self._frames: dict[str, int] = {}  # link name -> its body frame (a search by name)
        self.reset()

    def __enter__(self) -> _Evaluator:
        return self

    def __exit__(self, *_: object) -> None:
        """Its Data back for the next robot (the evaluator is not used after this)."""
        give_data(self._key, self.data)
        self.data = None

    def reset(self) -> None:
        """Back at `posture` (every other joint at its neutral value)."""
        self.q = self.pin.neutral(self.model)
        for name, value in self.posture.items():
            self.set(name, value)
        self.update()

    def set(self, joint: str, value: float) -> None:
        set_joint(self.model, self.q, joint, value)

    def update(self) -> None:
        self.pin.forwardKinematics(self.model, self.data, self.q)
        self.pin.updateFramePlacements(self.model, self.data)
        self.oMb = self.data.oMf[self.base_frame]

    def link(self, name: str) -> Any:
        """Placement of a link frame in base_link."""
        fid = self._frames.get(name)
        if fid is None:
            fid = self._frames[name] = self.model.getFrameId(name, self.pin.FrameType.BODY)
        return self.oMb.actInv(self.data.oMf[fid])

    def point(self, link: str, local: Any) -> np.ndarray:
        return np.asarray(self.link(link).act(np.asarray(local, dtype=float)))

    def direction(self, link: str, local: Any) -> np.ndarray:
        return np.asarray(self.link(link).rotation @ np.asarray(local, dtype=float))

    def mesh_parts(self, link: str, meshes: MeshFiles) \
            -> tuple[list[MeshPart], list[tuple[str, str]]]:
        """The mesh instances of `link` and the links fixed to it, in base_link."""
        links = [link, *(j.child for j in _fixed_descendants(self.facts, link))]
        placements = {name: self.link(name) for name in links}
        return mesh_parts(self.facts, links,
                          lambda name: (np.asarray(placements[name].rotation),
                                        np.asarray(placements[name].translation)), meshes)


def _shape_axis(shape: Shape) -> np.ndarray:
    return _rpy_z(shape.rpy)


@lru_cache(maxsize=256)
def _rpy_z(rpy: Vec3) -> np.ndarray:
    """The z axis of the frame turned by `rpy` (read-only: it is shared): the shapes of
    every roller of every variant turn by a few angles."""
    import pinocchio as pin

    z = np.asarray(pin.rpy.rpyToMatrix(*rpy) @ np.array([0.0, 0.0, 1.0]))
    z.flags.writeable = False
    return z


def round_shapes(facts: UrdfFacts, link: str, axis_local: np.ndarray) -> list[tuple[str, Shape]]:
    """(link, shape) of spheres and cylinders coaxial with `axis_local` on `link` and on links
    fixed to it; collision shapes before visual ones."""
    found: list[tuple[str, Shape]] = []
    for name in [link, *(j.child for j in _fixed_descendants(facts, link))]:
        for shape in facts.links[name].shapes:
            if shape.radius is None or shape.radius <= 0:
                continue
            coaxial = shape.kind == "cylinder" and name == link and \
                abs(float(_shape_axis(shape).dot(axis_local))) > ALIGNED
            if shape.kind == "sphere" or coaxial:
                found.append((name, shape))
    found.sort(key=lambda item: (item[1].role != "collision", -(item[1].radius or 0.0)))
    return found


def _fixed_descendants(facts: UrdfFacts, link: str) -> list[JointFact]:
    out: list[JointFact] = []
    for joint in facts.child_joints(link):
        if joint.type == "fixed":
            out.append(joint)
            out.extend(_fixed_descendants(facts, joint.child))
    return out


def _roller_joints(facts: UrdfFacts, wheel_link: str, motors: set[str]) -> list[JointFact]:
    """Passive movable joints below the wheel link: modelled mecanum/omni rollers."""
    return [j for j in facts.subtree_joints(wheel_link) if j.movable and j.name not in motors]


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.cross of two 3-vectors: the products and differences numpy's cross computes, one
    by one in the same order (the same numbers), without its argument handling, which costs
    ten times the arithmetic."""
    a0, a1, a2 = (float(x) for x in a)
    b0, b1, b2 = (float(x) for x in b)
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


# Dot products of two vectors here are `a.dot(b)`: numpy's `a @ b` of 1-d arrays calls the
# same dot function (the same numbers: test_kinematics), without matmul's dispatch, which
# costs twice the product of 3-vectors.
_Z = np.array([0.0, 0.0, 1.0])
_Z.flags.writeable = False


def _dot3(a: Sequence[float], b: Sequence[float]) -> float:
    """a.dot(b) of two 3-vectors in Python floats: numpy's dot of 1-d arrays adds the
    products to 0.0 left to right, each rounded (no fused multiply-add), so this is the
    same number (test_kinematics), without an array per operand."""
    return 0.0 + a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _np_mean(values: Sequence[float]) -> float:
    """float(np.mean(values)) of a list of floats: the sum np.mean takes (np.add.reduce, its
    pairwise summation) divided by the count, without np.mean's argument handling."""
    return float(np.add.reduce(np.array(values, dtype=float))) / len(values)


def _floats(vectors: Sequence[np.ndarray]) -> list[list[float]]:
    return [v.tolist() for v in vectors]


def _up(axis: np.ndarray) -> np.ndarray:
    """The base's up direction made perpendicular to the spin axis."""
    z = _Z
    perpendicular = z - float(z.dot(axis)) * axis
    if norm(perpendicular) < 0.1:
        raise GeometryError("the wheel axis is (almost) vertical in base_link")
    return _unit(perpendicular)


def _roller_geometry(ev: _Evaluator, joint: JointFact, rollers: list[JointFact],
                     origin: np.ndarray, axis: np.ndarray, up: np.ndarray,
                     meshes: Meshes) -> tuple[Rollers, np.ndarray]:
    """Turn the wheel so that its lowest roller is straight below the axis, then read it."""
    # each roller's shapes, once (they are the URDF's: turning the wheel does not move them)
    shapes_of = {r.name: round_shapes(ev.facts, r.child, np.asarray(r.axis)) for r in rollers}

    def centre(r: JointFact) -> np.ndarray:
        shapes = shapes_of[r.name]
        if shapes:
            return ev.point(shapes[0][0], shapes[0][1].xyz)
        at = ev.point(r.child, (0.0, 0.0, 0.0))
        files = _files(meshes)
        parts = ev.mesh_parts(r.child, files)[0] if files is not None else []
        return roller_centre(parts, at, _unit(ev.direction(r.child, r.axis)))

    down = -up
    before = [centre(r) for r in rollers]
    d = down.tolist()
    below = [_dot3(at, d) for at in _floats(before)]
    first = max(range(len(rollers)), key=below.__getitem__)  # the first lowest
    lowest = rollers[first]
    u = before[first] - origin
    u = u - float(u.dot(axis)) * axis
    angle = math.atan2(float(cross(down, u).dot(axis)), float(down.dot(u)))
    ev.set(joint.name, -angle)
    ev.update()
    c = ev.direction(lowest.child, lowest.axis)
    c = c - float(c.dot(_Z)) * _Z
    after = _floats([centre(r) for r in rollers])  # with the wheel turned
    o, x = _floats([origin, axis])
    # in Python floats: each difference and product is numpy's, each dot _dot3
    offsets = [(at[0] - o[0], at[1] - o[1], at[2] - o[2]) for at in after]
    along = [_dot3(offset, x) for offset in offsets]  # each roller centre along the axis
    radii = []
    for roller, offset, s in zip(rollers, offsets, along, strict=True):
        shapes = shapes_of[roller.name]
        if shapes:
            radial = (offset[0] - s * x[0], offset[1] - s * x[1], offset[2] - s * x[2])
            radii.append(math.sqrt(_dot3(radial, radial)) + (shapes[0][1].radius or 0.0))
    info = Rollers(len(rollers), lowest.name, _vec(_unit(c)),
                   round(max(radii), 12) if radii else None)
    return info, np.asarray(origin + axis * _np_mean(along))


def measure_wheel(facts: UrdfFacts, base_link: str, wheel: Wheel, posture: Mapping[str, float],
                  motors: set[str], meshes: Meshes = None,
                  evaluator: _Evaluator | None = None) -> WheelGeometry:
    """Geometry of one wheel joint in `base_link` at `posture`; joints in `motors` are never
    taken for rollers. Primitive shapes (a coaxial cylinder or sphere, roller cylinders)
    give the radius first; without them the meshes of the wheel and its rollers do.
    `evaluator`: one of the same facts, base link and posture, reset here (the wheels of a
    robot share it)."""
    if evaluator is None:
        ev = _Evaluator(facts, base_link, posture)
    else:
        ev = evaluator
        ev.reset()
    joint = facts.joints[wheel.joint]
    axis = _unit(ev.direction(joint.child, joint.axis))
    origin = ev.point(joint.child, (0.0, 0.0, 0.0))
    rollers = _roller_joints(facts, joint.child, motors)
    roller_info: Rollers | None = None
    problems: list[tuple[str, str]] = []
    # the hub's own round shapes count only without modelled rollers
    shapes = [] if rollers else round_shapes(facts, joint.child, np.asarray(joint.axis))
    up: np.ndarray | None = None  # measured once: the rollers' down, the contact's up
    if rollers:
        up = _up(axis)
        roller_info, center = _roller_geometry(ev, joint, rollers, origin, axis, up, meshes)
        radius, source = roller_info.radius, "modelled rollers"
    elif shapes:
        link, shape = shapes[0]
        c = ev.point(link, shape.xyz)
        center = origin + axis * float((c - origin).dot(axis))
        radius, source = shape.radius, f"{shape.kind} {shape.role}"
    else:
        center, radius, source = origin, None, "none"
    fallback = ""
    files = _files(meshes) if radius is None else None
    if files is not None:
        radius, source, center, roller_info, fallback = _from_meshes(
            ev, joint, rollers, origin, axis, center, roller_info, files, problems)
    up = _up(axis) if up is None else up
    contact = center - up * (radius if radius is not None else 0.0)
    rolling = cross(axis, up)
    return WheelGeometry(wheel, _vec(center), _vec(contact), _vec(axis), _vec(rolling), radius,
                         source if radius is not None else "none", roller_info, _vec(up),
                         tuple(problems), fallback)


def changed(radius: float, source: str, normal: float, normal_source: str) -> str:
    """`radius m from source instead of normal m from normal_source (+x %)`."""
    percent = (radius - normal) / normal * 100.0
    return (f"radius {radius:.6g} m from {source.removeprefix('mesh: ')} instead of "
            f"{normal:.6g} m from {normal_source.removeprefix('mesh: ')} "
            f"({percent:+.1f} %)").replace("(-", "(\u2212")


def _no_roller_shape(ev: _Evaluator, rollers: list[JointFact], origin: np.ndarray,
                     axis: np.ndarray, radius: float, source: str) -> str:
    """The fallback message of a wheel whose rollers give no radius (their cylinders are not
    about their joint axes, or they have no shape): the radius comes from the hub."""
    loose = []
    for roller in rollers:
        for shape in ev.facts.links[roller.child].shapes:
            if shape.kind == "cylinder" and shape.radius is not None:
                offset = ev.point(roller.child, shape.xyz) - origin
                loose.append(norm(offset - float(offset.dot(axis)) * axis)
                             + shape.radius)
    fix = "fix the roller joint axes or shapes, or declare wheels.radius"
    if not loose:
        return (f"radius {radius:.6g} m from {source.removeprefix('mesh: ')} instead of the "
                f"rollers: the rollers have no cylinder, sphere or mesh; {fix}")
    return (f"{changed(radius, source, max(loose), f'{len(rollers)} roller cylinders')}: the "
            f"roller cylinders are not about their joint axes ({rollers[0].name}: "
            f"{_axis_text(rollers[0].axis)}), so they are not measured as rollers; {fix}")


def _axis_text(axis: Vec3) -> str:
    return " ".join(f"{v:g}" for v in axis)


def _from_meshes(ev: _Evaluator, joint: JointFact, rollers: list[JointFact], origin: np.ndarray,
                 axis: np.ndarray, center: np.ndarray, roller_info: Rollers | None,
                 meshes: MeshFiles, problems: list[tuple[str, str]]) \
        -> tuple[float | None, str, np.ndarray, Rollers | None, str]:
    """Radius, its source, the centre, the rollers and the fallback message, measured from
    the meshes of the wheel link and its roller links (the vertices' largest distance from
    the spin axis)."""
    hub, missing = ev.mesh_parts(joint.child, meshes)
    problems += missing
    roller_parts = []
    for r in rollers:
        parts, missing = ev.mesh_parts(r.child, meshes)
        problems += missing
        roller_parts.append((parts, ev.point(r.child, (0.0, 0.0, 0.0)),
                             _unit(ev.direction(r.child, r.axis))))
    extent = mesh_extent(hub, roller_parts, origin, axis)
    if extent is None or problems:  # a missing part may be the one reaching farthest
        return None, "none", center, roller_info, ""
    if roller_info is None:  # a plain wheel: the contact line is the tread's centre plane
        center = origin + axis * extent.tread_offset
    else:
        roller_info = dataclasses.replace(roller_info, radius=extent.radius,
                                          roller_radius=extent.roller_radius)
    if rollers and not any(parts for parts, _, _ in roller_parts):  # the hub alone
        return extent.radius, extent.source, center, roller_info, _no_roller_shape(
            ev, rollers, origin, axis, extent.radius, extent.source)
    fallback = "" if extent.roller_reach is None else (
        changed(extent.radius, extent.source, *extent.roller_reach) + ": the wheel reaches "
        "beyond its rollers, which should touch the ground; check the meshes' origins and "
        "scales")
    return extent.radius, extent.source, center, roller_info, fallback


# Where a wheel's meshes are looked up: the files, a maker of them (called when a mesh is
# first needed), or None (primitive shapes only).
Meshes = MeshFiles | Callable[[], MeshFiles] | None


def _files(meshes: Meshes) -> MeshFiles | None:
    return meshes() if callable(meshes) else meshes


class _MeshFilesOf:
    """`mesh_files(robot)`, made when a wheel first needs a mesh: resolving the URDF's and
    the packages' paths asks the file system, and wheels with primitive shapes never need
    them."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.files: MeshFiles | None = None

    def __call__(self) -> MeshFiles:
        if self.files is None:
            self.files = mesh_files(self.robot)
        return self.files


def mesh_files(robot: Robot) -> MeshFiles:
    """Where `robot`'s URDF meshes are looked up: its packages, paths relative to its URDF."""
    return MeshFiles(robot.urdf.file.resolve().parent,
                     {k: v.resolve() for k, v in robot.urdf.packages.items()})


def wheel_geometry(robot: Robot) -> list[WheelGeometry]:
    """Geometry of every wheel of `robot`, in its description order."""
    posture = nominal_posture(robot)
    motors = {m.name for m in robot.motors}
    meshes = _MeshFilesOf(robot)
    if not robot.wheels.wheels:
        return []
    with _Evaluator(robot.facts, robot.urdf.base_link, posture) as ev:
        return [measure_wheel(robot.facts, robot.urdf.base_link, wheel, posture, motors, meshes,
                              ev) for wheel in robot.wheels.wheels]


def free_flyer(fixed: Any) -> Any:
    """The model `pin.buildModelFromXML(xml, pin.JointModelFreeFlyer())` builds, made from
    the fixed-base model of the same `xml` without parsing it again: a free-flyer joint
    `root_joint` at the universe, its frame, and `fixed` appended below it. Joints, frames,
    placements and inertias are the same numbers in the same order (only the nbodies counter
    differs, which no algorithm reads); `fixed` is not changed."""
    import pinocchio as pin

    base = pin.Model()
    joint = base.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root_joint")
    frame = base.addJointFrame(joint, 0)
    model = pin.appendModel(base, fixed, frame, pin.SE3.Identity())
    model.name = fixed.name
    return model


def free_flyer_structure(fixed: Any, model: Any) -> tuple[Any, ...] | None:
    """The structure key of `model`, `free_flyer(fixed)` with frames added, from `fixed`'s:
    free_flyer builds the same layout from every fixed-base model of one structure (a root
    free-flyer joint, then the fixed model's joints and frames in order), and frames added
    after it change only its sizes, which the key holds. None where `fixed` is not shared."""
    key = structure(fixed)
    return None if key is None else ("free flyer", *_sizes(model), key)


class SlipProbe:
    """Pinocchio's own velocity of wheel contact material points, on a free-flyer model of the
    robot built once: the base moves with a planar twist (vx, vy, wz in base_link), the wheels
    at given rates, and each contact point is a frame fixed to its wheel. One Data serves
    every posture (`at` rewrites it: a state is good until the next `at`); used as a context
    manager, the probe gives it back for the next robot (take_data) when done."""

    def __init__(self, robot: Robot, wheel_joints: Sequence[str]) -> None:
        import pinocchio as pin

        self.pin = pin
        fixed = pinocchio_model(robot.facts.kinematic_xml(robot.urdf.base_link))
        self.model = free_flyer(fixed)
        self.base_id = self.model.getFrameId(robot.urdf.base_link, pin.FrameType.BODY)
        self.ids = []
        for joint in wheel_joints:
            jid = self.model.getJointId(joint)
            self.ids.append((jid, self.model.addFrame(pin.Frame(
                f"{joint}_contact", jid, pin.SE3.Identity(), pin.FrameType.OP_FRAME))))
        self.data, self._key = take_data(self.model, free_flyer_structure(fixed, self.model))

    def __enter__(self) -> SlipProbe:
        return self

    def __exit__(self, *_: object) -> None:
        give_data(self._key, self.data)
        self.data = None

    def at(self, posture: Mapping[str, float]) -> tuple[Any, Any, Any]:
        """(q, data after forward kinematics, base_link's placement) at `posture`: the state
        wheel_frames() and errors() work on."""
        q = self.pin.neutral(self.model)
        for name, value in posture.items():
            set_joint(self.model, q, name, value)
        data = self.data
        self.pin.forwardKinematics(self.model, data, q)
        self.pin.updateFramePlacements(self.model, data)
        return q, data, data.oMf[self.base_id]

    def wheel_frames(self, state: tuple[Any, Any, Any]) -> list[Any]:
        """Each wheel joint's frame in base_link (Pinocchio's forward kinematics)."""
        _, data, base = state
        return [base.actInv(data.oMi[jid]) for jid, _ in self.ids]

    def errors(self, state: tuple[Any, Any, Any], contacts: Sequence[Any],
               directions: Sequence[Any],
               motions: Sequence[tuple[Sequence[float], Sequence[float]]]) -> list[float]:
        """For each (twist, rates) of `motions` and each wheel, the velocity [m/s] of the
        material point at its contact (base_link) along the direction that must not slip.
        The frame Jacobians are computed once for all motions."""
        pin = self.pin
        q, data, base = state
        for (jid, fid), contact in zip(self.ids, contacts, strict=True):
            world = base.act(np.asarray(contact, dtype=float))
            self.model.frames[fid].placement = pin.SE3(np.eye(3), data.oMi[jid].actInv(world))
        # computeFrameJacobian recomputes the placements it reads (along the frame's support
        # joints, from q) and writes only theirs and the frame's: the state's Data serves
        rows = []  # per wheel: no-slip direction (base frame) times the linear frame Jacobian
        for (_, fid), direction in zip(self.ids, directions, strict=True):
            jac = pin.computeFrameJacobian(self.model, data, q, fid,
                                           pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            rows.append(np.asarray(direction) @ (base.rotation.T @ jac[:3]))
        errors: list[float] = []
        columns = [self.model.joints[jid].idx_v for jid, _ in self.ids]  # each wheel's rate
        nv = self.model.nv
        for twist, rates in motions:
            # The free-flyer velocity is the root link's, in its own frame (the world at q
            # neutral): express the base twist there.
            v_base = pin.Motion(np.array([twist[0], twist[1], 0.0]),
                                np.array([0.0, 0.0, twist[2]]))
            v = np.zeros(nv)
            v[:6] = base.act(v_base).vector
            for column, rate in zip(columns, rates, strict=True):
                v[column] = rate
            errors.extend(float(row.dot(v)) for row in rows)
        return errors


def contact_slip(robot: Robot, geometry: list[WheelGeometry], directions: list[Vec3],
                 motions: list[tuple[tuple[float, float, float], list[float]]]) -> list[float]:
    """SlipProbe's errors at the nominal posture, the contacts where `geometry` puts them."""
    with SlipProbe(robot, [g.wheel.joint for g in geometry]) as probe:
        return probe.errors(probe.at(nominal_posture(robot)), [g.contact for g in geometry],
                            directions, motions)
