"""`mulinex-gen new`: a first robot description guessed from a URDF/xacro.

Guesses, each written down as a comment: the base link (named base_link, else the root),
the drive wheels (continuous joints with a round child link and no actuated joints below;
modelled rollers and passive casters recognised and left out), their positions from the
contact points' quadrants, the drive type (mecanum when the wheels are built of rollers at
about 45 degrees to their spin axes, omni when the rollers lie in the wheel plane, at about 90
degrees; else differential, none without wheels), and the remaining movable joints. Omni wheels
(guessed, or `--drive omni` for a URDF without modelled rollers) are named after their joints
and listed anticlockwise from the +x axis of the base: the IK's row order.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from generator.integrate.description_view import (
    DescriptionView,
    Item,
    modeline_for,
    relative,
    yaml_value,
)
from generator.integrate.hardware_import import fresh_description_items
from generator.kinematics.wheel_geometry import WheelGeometry, measure_wheel, round_shapes
from generator.model import drives
from generator.model.robot import Wheel
from generator.source.load import expand_urdf
from generator.source.meshes import MeshFiles
from generator.source.urdf import JointFact, UrdfFacts, parse_urdf, pinocchio_model

ROLLER_SLACK = 10.0  # degrees around 45 (mecanum rollers) or 90 (omni rollers)


@dataclass(frozen=True)
class Candidate:
    joint: JointFact
    geometry: WheelGeometry


@dataclass(frozen=True)
class Scaffold:
    view: DescriptionView
    guesses: tuple[str, ...]  # what the user should review


def _ancestors(facts: UrdfFacts, link: str) -> list[JointFact]:
    by_child = {j.child: j for j in facts.joints.values()}
    chain = []
    while link in by_child:
        joint = by_child[link]
        chain.append(joint)
        link = joint.parent
    return chain


def _is_wheel_like(facts: UrdfFacts, joint: JointFact) -> bool:
    spins = joint.type == "continuous" or (joint.type == "revolute" and not joint.bounded)
    if not spins or joint.mimic:
        return False
    shapes = round_shapes(facts, joint.child, np.asarray(joint.axis))
    below = facts.subtree_joints(joint.child)
    actuated = [j for j in below if j.movable and j.type != "continuous"]
    rollers = [j for j in below if j.type == "continuous"]
    return (bool(shapes) or bool(rollers)) and not actuated


def _vertical_in_base(facts: UrdfFacts, base: str, joint: JointFact) -> bool:
    """Is `joint`'s axis vertical in the base frame at the neutral posture (a caster swivel)?"""
    import pinocchio as pin

    model = pinocchio_model(facts.kinematic_xml(base))
    data = model.createData()
    q = pin.neutral(model)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    base_m = data.oMf[model.getFrameId(base, pin.FrameType.BODY)]
    child = data.oMf[model.getFrameId(joint.child, pin.FrameType.BODY)]
    axis = base_m.rotation.T @ child.rotation @ np.asarray(joint.axis)
    return abs(float(axis[2])) > 0.9


def find_wheels(facts: UrdfFacts, base: str, meshes: MeshFiles | None = None) \
        -> tuple[list[Candidate], list[str]]:
    """Drive-wheel candidates and notes about joints left out (rollers, casters)."""
    notes = []
    wheel_like = [j for j in facts.joints.values() if _is_wheel_like(facts, j)]
    names = {j.name for j in wheel_like}
    found = []
    for joint in wheel_like:
        chain = _ancestors(facts, joint.parent)
        if any(a.name in names for a in chain):
            continue  # a roller of a wheel found above it
        swivel = next((a for a in chain if a.type == "continuous"
                       and _vertical_in_base(facts, base, a)), None)
        if swivel is not None:
            notes.append(f"{joint.name}: passive caster wheel (swivels about {swivel.name}); "
                         "left out")
            continue
        probe = Wheel("?", joint.name, True)
        geometry = measure_wheel(facts, base, probe, {}, set(), meshes)
        found.append(Candidate(joint, geometry))
        if geometry.rollers is not None:
            notes.append(f"{joint.name}: {geometry.rollers.count} modelled rollers recognised "
                         "(passive joints, left out)")
    return found, notes


def _roller_angle(g: WheelGeometry) -> float | None:
    """The angle [deg] between the contact roller's axis and the wheel's spin axis: 45 for
    mecanum rollers, 90 for omni rollers (in the wheel plane); None without rollers."""
    if g.rollers is None:
        return None
    c, a = np.asarray(g.rollers.contact_axis), np.asarray(g.axis)
    cos = abs(float(c @ a)) / float(np.linalg.norm(c) * np.linalg.norm(a))
    return math.degrees(math.acos(min(1.0, cos)))


def _bearing(g: WheelGeometry) -> float:
    """Direction [deg, 0..360) of the contact from the base centre, anticlockwise from +x."""
    return math.degrees(math.atan2(g.contact[1], g.contact[0])) % 360.0


def _wheel_name(joint: str) -> str:
    """A wheel name from its joint: capitals, without the _WHEEL/_JOINT/_JNT suffixes."""
    name = re.sub(r"[^A-Z0-9]+", "_", joint.upper()).strip("_")
    for suffix in ("_JOINT", "_JNT", "_LINK", "_WHEEL"):
        name = name.removesuffix(suffix)
    return name


def _position(kind: drives.Drive, x: float, y: float) -> str:
    """The drive's position of a contact point at (x, y): side, and end where it has ends."""
    sx, sy = 1 if x > 0 else -1, 1 if y > 0 else -1
    side = [(p, px) for p, (px, py) in kind.positions.items() if py == sy]
    return next((p for p, px in side if px == sx), None) or next(p for p, px in side if px == 0)


def _ends(candidates: list[Candidate], kind: drives.Drive) -> list[tuple[Candidate, str]]:
    """Each wheel's position: by the quadrant of its contact, or front, middle and hind along
    a side with as many wheels as the drive has positions there (a middle pair)."""
    out = []
    for sy in (1, -1):
        side = sorted((c for c in candidates if (c.geometry.contact[1] > 0) == (sy > 0)),
                      key=lambda c: -c.geometry.contact[0])
        spots = sorted((p for p, (_, py) in kind.positions.items() if py == sy),
                       key=lambda p: -kind.positions[p][0])  # front, middle, hind
        if len(spots) > 2 and len(side) == len(spots):
            out += list(zip(side, spots, strict=True))
        else:
            out += [(c, _position(kind, c.geometry.contact[0], c.geometry.contact[1]))
                    for c in side]
    return out


def _named(candidates: list[Candidate], kind: drives.Drive) \
        -> tuple[dict[str, list[str]], list[str]]:
    """Freely named wheels (omni): anticlockwise from +x, named after their joints (W1, W2,
    ... where those names would not be valid or unique)."""
    ordered = sorted(candidates, key=lambda c: _bearing(c.geometry))
    names = [_wheel_name(c.joint.name) for c in ordered]
    if len(set(names)) < len(names) or not all(re.fullmatch(drives.WHEEL_NAME, n)
                                               for n in names):
        names = [f"W{i + 1}" for i in range(len(ordered))]
    problems = [] if len(ordered) >= kind.min_wheels else [
        f"{kind.article} {kind.name} drive needs at least {kind.min_wheels} wheels, the URDF "
        f"has {len(ordered)}: check the wheels or choose another --drive"]
    return {n: [c.joint.name] for n, c in zip(names, ordered, strict=True)}, problems


def _positions(candidates: list[Candidate], kind: drives.Drive) \
        -> tuple[dict[str, list[str]], list[str]]:
    if kind.named:
        return _named(candidates, kind)
    if not kind.grouped:
        out: dict[str, list[str]] = {}
        for c, key in _ends(candidates, kind):
            out.setdefault(key, []).append(c.joint.name)
        return out, [f"{kind.name} needs {'at most' if key in kind.optional else 'exactly'} "
                     f"one wheel at {key}, the URDF has {len(out.get(key, []))}: set "
                     f"wheels.joints.{key} by hand" for key in kind.positions
                     if len(out.get(key, [])) != 1 and not (key in kind.optional
                                                            and not out.get(key))]
    out = {k: [] for k in kind.positions}
    for c in sorted(candidates, key=lambda c: -c.geometry.contact[0]):  # front wheels first
        out[_position(kind, c.geometry.contact[0], c.geometry.contact[1])].append(c.joint.name)
    out = {k: v for k, v in out.items() if v}
    return out, [f"no wheel on the {key.lower()} side (contact y {'> 0' if sy > 0 else '< 0'}); "
                 "check wheels.joints" for key, (_, sy) in kind.positions.items()
                 if key not in out]


def _guess_drive(candidates: list[Candidate], requested: str | None) -> tuple[str, str]:
    if requested:
        return requested, "given with --drive"
    if not candidates:
        return drives.NONE, "guess: no drive wheels found"
    angles = [_roller_angle(c.geometry) for c in candidates]
    n = len(candidates)
    mecanum, omni = drives.DRIVES[drives.Mecanum.name], drives.DRIVES[drives.Omni.name]
    if all(a is not None and abs(a - 45.0) < ROLLER_SLACK for a in angles):
        if _at_mecanum_positions([c.geometry for c in candidates], mecanum):
            return mecanum.name, (f"guess: {n} wheels built of rollers at about 45 deg to "
                                  "their spin axes")
        return drives.Rollers.name, (f"guess: {n} wheels built of rollers at about 45 deg to "
                                     "their spin axes, not at mecanum's corners (and middle "
                                     "pair): each named, its rollers the URDF's")
    if n >= omni.min_wheels and all(a is not None and abs(a - 90.0) < ROLLER_SLACK
                                    for a in angles):
        return omni.name, (f"guess: {n} wheels built of rollers in the wheel plane (omni "
                           "wheels)")
    axes = [np.asarray(c.geometry.axis) for c in candidates]
    parallel = all(abs(abs(float(a @ axes[0])) - 1.0) < 1e-6 for a in axes)
    hint = "omni if they are omni wheels" if not parallel else \
        "mecanum if they are mecanum wheels"
    return drives.Differential.name, (f"guess: {n} plain wheels"
                                      f"{'' if parallel else ' (spin axes not parallel)'}; use "
                                      f"--drive {hint} without modelled rollers")


def _at_mecanum_positions(geometry: list[WheelGeometry], mecanum: drives.Drive,
                          slack: float = 1e-3) -> bool:
    """The contacts form mecanum's rectangle (four corners), with a middle pair at x = 0 for
    six, within `slack` [m] (the default geometry tolerance)."""
    if len(geometry) not in (len(mecanum.required), len(mecanum.positions)):
        return False
    xs = [g.contact[0] for g in geometry]
    ys = [g.contact[1] for g in geometry]
    corners = [i for i, x in enumerate(xs) if abs(x) > slack]
    middle = [i for i, x in enumerate(xs) if abs(x) <= slack]
    if len(corners) != len(mecanum.required) or sum(ys[i] > 0 for i in middle) * 2 != \
            len(middle):
        return False
    lx, ly = (sum(abs(v[i]) for i in corners) / len(corners) for v in (xs, ys))
    quadrants = {(xs[i] > 0, ys[i] > 0) for i in corners}
    return len(quadrants) == 4 and all(
        abs(abs(xs[i]) - lx) <= slack and abs(abs(ys[i]) - ly) <= slack for i in corners)


def _roller_axes_items(candidates: list[Candidate], positions: dict[str, list[str]]) \
        -> list[Item]:
    """wheels.roller_axes for roller wheels without modelled rollers: the X pattern guessed
    from each contact's quadrant (front left and hind right 135 deg, the others 45; a wheel
    at x = 0 like the front wheel of its side)."""
    by_joint = {c.joint.name: c.geometry for c in candidates}
    out = []
    for key, names in positions.items():
        x, y = by_joint[names[0]].contact[0], by_joint[names[0]].contact[1]
        rho = drives.Mecanum.diagonal(1 if x > 1e-3 else -1 if x < -1e-3 else 0,
                                      1 if y > 0 else -1)
        angle = 135 if rho > 0 else 45
        out.append(Item(key, str(angle), f"guess: X pattern at ({x:+.3f}, {y:+.3f}) m (no "
                        "modelled rollers); the ground direction of its contact roller's axis, "
                        "check it"))
    return out


def _radius_item(candidates: list[Candidate]) -> tuple[Item, list[str]]:
    """The radius measured from the URDF (shapes or meshes), or a TODO when it has none."""
    radii = [c.geometry.radius for c in candidates]
    if any(r is None for r in radii):
        missing = [c.joint.name for c in candidates if c.geometry.radius is None]
        problems = [p for c in candidates for _, p in c.geometry.problems]
        why = f" ({problems[0]})" if problems else ""
        return (Item("radius", "0.05", f"TODO: the URDF gives no radius for "
                     f"{', '.join(missing)}{why}; measure it"),
                ["wheels.radius: the URDF gives no radius; measure and set it"])
    mean = round(sum(r for r in radii if r is not None) / len(radii), 12)
    sources = sorted({c.geometry.radius_source for c in candidates})
    return Item("radius", yaml_value(mean), f"measured in the URDF: {'; '.join(sources)} (remove "
                "the key to derive it at every run)"), []


def _kinematics_item(facts: UrdfFacts, candidates: list[Candidate], joints: set[str]) \
        -> list[Item]:
    """`kinematics: posture` when a joint of `joints` moves a wheel (wheels on legs)."""
    moving = sorted({j.name for c in candidates for j in _ancestors(facts, c.joint.parent)
                     if j.name in joints})
    if not moving:
        return []
    shown = ", ".join(moving[:4]) + (" ..." if len(moving) > 4 else "")
    return [Item("kinematics", '"posture"', f"guess: the wheels sit on actuated joints ({shown}): "
                 "J(q) follows them; `fixed` evaluates the geometry once at the nominal posture")]


def _limits_text(joint: JointFact) -> str:
    lim = joint.limits
    if joint.bounded and lim is not None:
        unit = "m" if joint.type == "prismatic" else "rad"
        return f"{joint.type}, limits [{lim.lower:g}, {lim.upper:g}] {unit}"
    return joint.type


def _on_legs(facts: UrdfFacts, candidates: list[Candidate], joints: list[JointFact]) -> bool:
    """A wheel sits on an actuated joint (a leg)."""
    names = {j.name for j in joints}
    return any(j.name in names for c in candidates for j in _ancestors(facts, c.joint.parent))


def _stream_loss_item(wheels: bool, legs: bool) -> list[Item]:
    """ros2_controllers' stream loss (brake to zero, resume) for a new robot without legs; a
    robot with legs gets omni_controller's (INACTIVE until ~/activate_srv)."""
    if not wheels:
        return []
    if legs:
        return [Item("on_stream_loss", '"inactive"', "guess: the robot has legs; INACTIVE until "
                     "~/activate_srv after a twist stream loss (stop brakes and resumes)")]
    return [Item("on_stream_loss", '"stop"', "no legs: brake to zero after a twist stream loss "
                 "and resume when twists return (ros2_controllers); inactive waits for "
                 "~/activate_srv")]


def scaffold(name: str, urdf: Path, args: dict[str, str], packages: dict[str, Path],
             drive: str | None, target: Path) -> Scaffold:
    """The description of `urdf` to be written at `target` (robots/<name>/robot.yaml)."""
    facts = parse_urdf(expand_urdf(urdf.resolve(), args, packages))
    base = "base_link" if "base_link" in facts.links else facts.root_link
    base_note = "the link named base_link" if base == "base_link" else \
        "guess: the root link (no link is named base_link)"
    candidates, notes = find_wheels(facts, base, MeshFiles(urdf.resolve().parent, packages))
    drive, drive_note = _guess_drive(candidates, drive)
    kind = drives.drive(drive)
    if kind is None:
        candidates = []
    positions, problems = _positions(candidates, kind) if candidates and kind else ({}, [])
    wheel_names = {n for names in positions.values() for n in names}
    rollers = {j.name for c in candidates for j in facts.subtree_joints(c.joint.child)}
    passive = {j.name for j in facts.joints.values() if _is_wheel_like(facts, j)} - wheel_names
    joints = [j for j in facts.joints.values() if j.movable and not j.mimic
              and j.name not in wheel_names | rollers | passive]
    if passive - rollers:
        notes.append(f"left out wheel-like joints that are not drive wheels: "
                     f"{', '.join(sorted(passive - rollers))}")
    skipped = [j.name for j in facts.joints.values() if j.mimic]
    if skipped:
        notes.append(f"left out {len(skipped)} mimic joint(s) (not commandable): "
                     f"{', '.join(skipped[:6])}{' ...' if len(skipped) > 6 else ''}")
    by_joint = {c.joint.name: c.geometry for c in candidates}
    wheel_items = []
    for key, names in positions.items():
        if kind and not kind.grouped and len(names) == 1:
            g = by_joint[names[0]]
            where = f"guess: contact at ({g.contact[0]:+.3f}, {g.contact[1]:+.3f}) m"
            if kind.named:
                where += (f", {_bearing(g):.0f} deg anticlockwise from +x; the name is the "
                          "joint's, the order the IK's")
            wheel_items.append(Item(key, yaml_value(names[0]), where))
        else:
            ys = ", ".join(f"{by_joint[n].contact[1]:+.3f}" for n in names)
            wheel_items.append(Item(key, yaml_value(names), f"guess: contact y = {ys} m"))
    params = []
    roller_axes: list[Item] = []
    if kind and kind.rollers and not any(c.geometry.rollers for c in candidates):
        if kind.named:
            roller_axes = _roller_axes_items(candidates, positions)
        else:
            params.append(Item("mecanum_angle", "135.0", "guess: standard X pattern (no "
                               "modelled rollers to derive it from); check the roller "
                               "orientation"))
    if kind and candidates:
        radius, problem = _radius_item(candidates)
        params.append(radius)
        problems += problem
        params += _kinematics_item(facts, candidates, {j.name for j in joints})
    rel_urdf = relative(urdf, target)
    view = DescriptionView(
        modeline=modeline_for(target),
        header=(f"Written by `mulinex-gen new` from {urdf.name}. Every guess is marked; review "
                "them, then run `mulinex-gen validate`.",),
        name=name,
        description=f"{facts.robot_name or name} (described by mulinex-gen new)",
        urdf_file=rel_urdf,
        urdf_args=tuple(Item(k, yaml_value(v)) for k, v in sorted(args.items())),
        urdf_packages=tuple(Item(k, yaml_value(relative(v, target)))
                            for k, v in sorted(packages.items())),
        base_link=Item("base_link", yaml_value(base), base_note),
        ros=(Item("distro", '"jazzy"'), Item("controller_name", '"omni_controller"')),
        hardware=fresh_description_items(sim=False),
        drive=Item("drive", yaml_value(drive), drive_note),
        wheel_joints=tuple(wheel_items),
        wheel_params=tuple(params),
        twist_limits=tuple(Item(a, "1.0" if a == "z" else "0.5") for a in kind.axes)
        if kind else (),
        joints=tuple(Item("", yaml_value(j.name), _limits_text(j)) for j in joints),
        second_encoder_joints=(),
        distributors=(),
        postures=(),
        command=(Item("input_frequency", "100"), Item("best_effort_qos", "true"),
                 *_stream_loss_item(bool(kind and candidates), _on_legs(facts, candidates,
                                                                        joints))),
        safety=(),
        publish=(Item("odometry", "true" if kind else "false"),
                 Item("performance", "true")),
        notes=tuple(notes),
        roller_axes=tuple(roller_axes),
    )
    return Scaffold(view, tuple(problems))
