"""Stage 2b — semantic checks of a schema-valid description against its URDF.

Each check is a small generator of diagnostics; `check` runs all of them and never stops
at the first problem. Data passed in already carries the schema's defaults.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

from generator.base import naming
from generator.base.diagnostics import Diagnostic, Severity
from generator.base.literals import XACRO_UNSAFE
from generator.model import drives, endpoints, hardware
from generator.source.load import PathKey, SourceDoc, dotted
from generator.source.urdf import Limits, UrdfFacts


@dataclass(frozen=True)
class Context:
    doc: SourceDoc
    data: dict[str, Any]  # schema-valid, defaults filled
    facts: UrdfFacts

    def error(self, path: PathKey, message: str, key: bool = False) -> Diagnostic:
        return self._diag(path, message, Severity.ERROR, key)

    def warning(self, path: PathKey, message: str, key: bool = False) -> Diagnostic:
        return self._diag(path, message, Severity.WARNING, key)

    def _diag(self, path: PathKey, message: str, severity: Severity, key: bool) -> Diagnostic:
        mark = self.doc.key_mark(path) if key else self.doc.mark(path)
        return Diagnostic(self.doc.file, mark, dotted(path), message, severity)


Check = Callable[[Context], Iterator[Diagnostic]]


def _suggest(name: str, options: list[str]) -> str:
    near = difflib.get_close_matches(name, options, n=1, cutoff=0.6)
    return f"; did you mean {near[0]!r}?" if near else ""


def joint_paths(ctx: Context) -> Iterator[tuple[PathKey, str, str]]:
    """(path, joint name, role) of every joint the description commands."""
    joints = ctx.data["wheels"].get("joints") or {}
    for position, names in joints.items():
        if isinstance(names, str):
            yield ("wheels", "joints", position), names, "wheel"
        else:
            for i, name in enumerate(names):
                yield ("wheels", "joints", position, i), name, "wheel"
    for i, name in enumerate(ctx.data["joints"]):
        yield ("joints", i), name, "joint"


def check_base_link(ctx: Context) -> Iterator[Diagnostic]:
    base = ctx.data["urdf"]["base_link"]
    if base in ctx.facts.links:
        return
    root = ctx.facts.root_link
    hint = _suggest(base, sorted(ctx.facts.links)) or f"; its root link is {root!r}"
    if ctx.doc.get(("urdf", "base_link")) is not None:
        yield ctx.error(("urdf", "base_link"), f"link {base!r} is not in the URDF{hint}")
    else:  # the default: the URDF's root link was renamed
        yield ctx.facts.located(f"link {root}", f"link[{root}]", f"the root link is {root!r}, "
                                f"not {base!r} (the default of urdf.base_link); rename it, or "
                                f"set urdf.base_link: {root} in the description")


def check_root_inertia(ctx: Context) -> Iterator[Diagnostic]:
    """robot_state_publisher's kdl_parser: "The root link X has an inertia specified in the
    URDF, but KDL does not support a root link with an inertia." on every start."""
    root = ctx.facts.root_link
    if not root or not ctx.facts.root_has_inertia:
        return
    message = (f"the root link {root!r} has an <inertial>: KDL (robot_state_publisher) ignores "
               "it and warns on every start; add a root link without inertia, e.g. "
               f'<link name="base_footprint"/> and a fixed joint base_footprint -> {root} '
               "(the generated mock and Gazebo URDFs move the inertia to a fixed child link "
               "instead, which keeps every frame)")
    # A warning: the robot's own bring-up (robot_state_publisher on this URDF) prints it on
    # every start; the generated mock and Gazebo URDFs avoid it.
    yield ctx.facts.located(f"link {root}", f"link[{root}]", message, Severity.WARNING)


def check_joints_exist(ctx: Context) -> Iterator[Diagnostic]:
    movable = sorted(n for n, j in ctx.facts.joints.items() if j.movable)
    for path, name, role in joint_paths(ctx):
        fact = ctx.facts.joints.get(name)
        if fact is None:
            yield ctx.error(path, f"joint {name!r} is not in the URDF{_suggest(name, movable)}")
        elif not fact.movable:
            kinds = "continuous" if role == "wheel" else "revolute, continuous or prismatic"
            yield ctx.error(path, f"joint {name!r} is {fact.type} in the URDF; a {role} must "
                            f"be {kinds}")
        elif fact.mimic:
            yield ctx.error(path, f"joint {name!r} mimics {fact.mimic!r} in the URDF and cannot "
                            "be commanded; list the joint it mimics instead")
        elif role == "wheel" and fact.type == "revolute" and fact.limits is not None:
            message = f"wheel joint {name!r} {_revolute_wheel(fact.limits)}"
            if fact.bounded:  # a joint that turns a little: perhaps the wrong joint listed
                yield ctx.error(path, message)
            else:
                yield ctx.facts.located(f"joint {name}", f"joint[{name}]", message)
        elif role == "wheel" and fact.type == "prismatic":
            yield ctx.error(path, f"wheel joint {name!r} is prismatic; a wheel must be continuous")


def _revolute_wheel(lim: Limits) -> str:
    """Why a revolute wheel joint is refused, whatever its range: a driven wheel's angle grows
    without end, URDF cannot write an unbounded revolute joint (urdfdom requires <limit> with
    finite numbers, omitted lower/upper are 0), and ros2_control's joint limits (read from the
    URDF; a continuous joint gets angle wraparound instead) and simulators stop a revolute
    joint at its limits. `continuous` is the URDF type without position limits (Pinocchio: an
    unbounded revolute joint)."""
    lower, upper = lim.lower or 0.0, lim.upper or 0.0
    if upper <= lower:
        turns = (f"is revolute with lower {lower:.6g} and upper {upper:.6g} (omitted limits are "
                 "0), so it cannot turn at all")
    else:
        span = upper - lower
        turns = (f"is revolute with limits [{lower:.6g}, {upper:.6g}] rad, so it turns at most "
                 f"{span:.3g} rad ({span / (2 * math.pi):.3g} turns) before its limits stop it "
                 "(ros2_control's joint limiter reads them from the URDF, simulators enforce "
                 "them)")
    return (f"{turns}; a driven wheel turns without end and a URDF revolute joint is always "
            "bounded: make it type=\"continuous\" in the URDF (its <limit effort velocity> "
            "stays, lower/upper go)")


def check_roles(ctx: Context) -> Iterator[Diagnostic]:
    seen: dict[str, PathKey] = {}
    for path, name, _ in joint_paths(ctx):
        if name in seen:
            yield ctx.error(path, f"joint {name!r} is already used at {dotted(seen[name])}; a "
                            "joint has one role: remove one of them")
        else:
            seen[name] = path


def check_names(ctx: Context) -> Iterator[Diagnostic]:
    problem = naming.robot_name_problem(ctx.data["name"])
    if problem:
        yield ctx.error(("name",), f"{ctx.data['name']!r} {problem}")
    for path, name, _ in joint_paths(ctx):
        problem = naming.identifier_problem(name)
        if problem:
            yield ctx.error(path, f"joint name {name!r} {problem}; rename the joint in the URDF")
    for i, name in enumerate(ctx.data["distributors"]):
        problem = naming.identifier_problem(name)
        if problem:
            yield ctx.error(("distributors", i), f"distributor name {name!r} {problem}")
    joints = {name for _, name, _ in joint_paths(ctx)}
    for i, name in enumerate(ctx.data["distributors"]):
        if name in joints:
            yield ctx.error(("distributors", i), f"distributor {name!r} has the name of a joint; "
                            "their interfaces would collide: rename it")
    system = hardware.interface_set(ctx.data["hardware"]).system
    clashes = [(p, n) for p, n, _ in joint_paths(ctx)] + [
        (("distributors", i), n) for i, n in enumerate(ctx.data["distributors"])]
    for path, name in clashes:
        if system and name == system:
            yield ctx.error(path, f"{name!r} is the name the pi3hat plugin exports its system "
                            f"states under ({name}/validity_loss, {name}/cycle_duration); "
                            "their interfaces would collide: rename it")
    package = naming.controller_package(ctx.data["name"])
    if package == ctx.data["ros"]["messages"]["package"]:
        yield ctx.error(("ros", "messages", "package"), f"the message package must not be named "
                        f"like the controller package {package!r}; rename it")
    if ctx.data["name"] == ctx.data["ros"]["messages"]["package"]:
        yield ctx.error(("ros", "messages", "package"), f"the message package must not be named "
                        f"like the robot: both are folders {ctx.data['name']!r} of the output; "
                        "rename it")


# The controller's own services (generator/model/endpoints.py): no posture may take them.
RESERVED_SERVICES = endpoints.reserved_services()


def check_postures(ctx: Context) -> Iterator[Diagnostic]:
    joints = list(ctx.data["joints"])
    services: dict[str, str] = {}
    for name, cfg in ctx.data["postures"].items():
        if not joints:
            yield ctx.error(("postures", name), f"posture {name!r} needs joints to move but the "
                            "robot has none; remove it or list the joints", key=True)
            continue
        for at in _segment_paths(name, cfg):
            yield from _posture_targets(ctx, at, joints)
        yield from _posture_service(ctx, name, cfg, services)
        if cfg.get("lock_wheels") and not ctx.data["wheels"].get("joints"):
            yield ctx.warning(("postures", name, "lock_wheels"), "the robot has no wheels to "
                              "lock; remove lock_wheels")


def _segment_paths(name: str, cfg: dict[str, Any]) -> Iterator[PathKey]:
    """The paths of the `joints` mappings of a posture: its waypoints, then its target."""
    for k in range(len(cfg.get("waypoints", []))):
        yield ("postures", name, "waypoints", k, "joints")
    yield ("postures", name, "joints")


def _posture_targets(ctx: Context, at: PathKey, joints: list[str]) -> Iterator[Diagnostic]:
    values = ctx.doc.get(at) or {}
    for joint, q in values.items():
        if joint not in joints:
            yield ctx.error((*at, joint), f"{joint!r} is not in joints; a posture moves the "
                            f"joints listed under `joints`{_not_listed_hint(ctx, joint, joints)}",
                            key=True)
        else:
            yield from _within_limits(ctx, (*at, joint), joint, float(q))


def _within_limits(ctx: Context, at: PathKey, joint: str, q: float) -> Iterator[Diagnostic]:
    fact = ctx.facts.joints.get(joint)
    if fact is None or not fact.bounded or fact.limits is None:
        return
    lo, hi = fact.limits.lower, fact.limits.upper
    assert lo is not None and hi is not None
    if not lo <= q <= hi:
        yield ctx.error(at, f"{q:g} is outside the URDF limits [{lo:g}, {hi:g}] of joint "
                        f"{joint}; choose a value inside them")


def _posture_service(ctx: Context, name: str, cfg: dict[str, Any],
                     services: dict[str, str]) -> Iterator[Diagnostic]:
    service = cfg.get("service", f"{name}_srv")
    given = "service" in (ctx.doc.get(("postures", name)) or {})
    at: PathKey = ("postures", name, "service") if given else ("postures", name)
    if service in RESERVED_SERVICES:
        yield ctx.error(at, f"service {service!r} is one of the controller's own services "
                        f"({', '.join(RESERVED_SERVICES)}); choose another name", key=not given)
    elif service in services:
        yield ctx.error(at, f"service {service!r} is already the service of posture "
                        f"{services[service]!r}; give each posture its own", key=not given)
    services.setdefault(service, name)


def check_safety(ctx: Context) -> Iterator[Diagnostic]:
    safety = ctx.data["safety"]
    if not safety["enabled"]:
        return
    warning, critical = safety["temp_warning_threshold"], safety["temp_critical_threshold"]
    if warning >= critical:
        yield ctx.error(("safety", "temp_critical_threshold"), f"{critical:g} degC is not above "
                        f"temp_warning_threshold ({warning:g} degC); WARNING must come first")
    joints = list(ctx.data["joints"])
    for joint, q in safety["default_config"].items():
        at: PathKey = ("safety", "default_config", joint)
        if joint not in joints:
            yield ctx.error(at, f"{joint!r} is not in joints{_not_listed_hint(ctx, joint, joints)}",
                            key=True)
        else:
            yield from _within_limits(ctx, at, joint, float(q))
    if safety["default_config"] and safety["critical_strategy"] != "default_config":
        yield ctx.warning(("safety", "default_config"), "only the default_config strategy uses "
                          f"these targets; critical_strategy is {safety['critical_strategy']!r}",
                          key=True)
    measured = not hardware.interface_set(ctx.data["hardware"]).sim
    if not measured and safety["heartbeat_timeout"] <= 0:
        yield ctx.warning(("safety", "enabled"), "the sim interface set measures no temperature "
                          "or voltage and the heartbeat is off (heartbeat_timeout 0): the "
                          "supervisor has nothing to watch")


def _not_listed_hint(ctx: Context, name: str, listed: list[str]) -> str:
    """`name` is missing from a list: add it (a real joint) or a typo of a listed name."""
    fact = ctx.facts.joints.get(name)
    if fact is not None and fact.movable:
        return f"; add {name!r} to joints"
    return _suggest(name, listed)


def check_second_encoders(ctx: Context) -> Iterator[Diagnostic]:
    motors = [name for _, name, _ in joint_paths(ctx)]
    for i, name in enumerate(ctx.data["second_encoder_joints"]):
        if name not in motors:
            yield ctx.error(("second_encoder_joints", i), f"{name!r} is not a motor joint (a "
                            f"wheel or an entry of joints){_not_listed_hint(ctx, name, motors)}")


def check_nominal_posture(ctx: Context) -> Iterator[Diagnostic]:
    posture = ctx.data["wheels"].get("nominal_posture") or {}
    for name, q in posture.items():
        path: PathKey = ("wheels", "nominal_posture", name)
        fact = ctx.facts.joints.get(name)
        if fact is None:
            movable = sorted(n for n, j in ctx.facts.joints.items() if j.movable)
            yield ctx.error(path, f"joint {name!r} is not in the URDF{_suggest(name, movable)}",
                            key=True)
        elif not fact.movable:
            yield ctx.error(path, f"joint {name!r} is {fact.type} in the URDF; a posture lists "
                            "movable joints only", key=True)
        elif fact.bounded and fact.limits is not None:
            lo, hi = fact.limits.lower, fact.limits.upper
            assert lo is not None and hi is not None
            if not lo <= q <= hi:
                yield ctx.error(path, f"{q:g} is outside the URDF limits [{lo:g}, {hi:g}] of "
                                f"joint {name}; choose a value inside them")


def check_sim_performance(ctx: Context) -> Iterator[Diagnostic]:
    sim = hardware.interface_set(ctx.data["hardware"]).sim
    # Only when asked for: the default (true) applies to the pi3hat interface set alone.
    if sim and ctx.doc.get(("publish", "performance")) is True:
        yield ctx.warning(("publish", "performance"), "performance statistics come from the "
                          "pi3hat hardware; with the sim interface set "
                          f"{endpoints.endpoint('performance').name} is not published")


TWIST_AXES = {"x": "linear.x (vx)", "y": "linear.y (vy)", "z": "angular.z (wz)"}


def check_twist_limits(ctx: Context) -> Iterator[Diagnostic]:
    """A limit of 0 disables its axis; all of them 0 leaves a wheeled base that never moves."""
    wheels = ctx.data["wheels"]
    kind = drives.drive(wheels["drive"])
    if kind is None:
        return
    axes = kind.axes
    if all(wheels["twist_limits"][a] == 0 for a in axes):
        yield ctx.warning(("wheels", "twist_limits"), f"every twist limit ({', '.join(axes)}) "
                          "is 0, which disables that axis: the wheels never move")
    for a in "xyz":
        declared = ctx.doc.get(("wheels", "twist_limits", a))
        if a not in axes and declared is not None and declared != 0:
            yield ctx.error(("wheels", "twist_limits", a), f"a {kind.name} drive cannot "
                            f"produce or observe {TWIST_AXES[a]}: its limit must be 0 or left "
                            "out")


def check_motion_limits(ctx: Context) -> Iterator[Diagnostic]:
    """Motion limits bound the drive's axes only: vy of a drive without a lateral axis is 0."""
    wheels = ctx.data["wheels"]
    kind = drives.drive(wheels["drive"])
    limits = wheels.get("motion_limits") or {}
    if kind is None:
        return
    for axis in limits:
        if axis not in kind.axes:
            yield ctx.error(("wheels", "motion_limits", axis), f"a {kind.name} drive has no "
                            f"axis {axis} (its axes: {', '.join(kind.axes)}); remove "
                            f"motion_limits.{axis}")


def check_hardware_parameters(ctx: Context) -> Iterator[Diagnostic]:
    """Values go into the generated xacro, where `$`-runs are xacro syntax (render.xacro_text
    escapes `${`/`$(`; two or more `$` before anything else have no literal form)."""
    for name, value in ctx.data["hardware"]["custom"]["parameters"].items():
        if isinstance(value, str) and XACRO_UNSAFE.search(value):
            yield ctx.error(("hardware", "custom", "parameters", name), f"{value!r} contains "
                            "`$$` not followed by `{` or `(`, which xacro cannot read in the "
                            "generated <ros2_control> xacro; use a single `$`")


# Declared lengths the kinematics divides by: below this they are no wheel geometry at all
# (and 1/r overflows for subnormal numbers). Checked before the kinematics runs.
MIN_LENGTH = 1e-4  # [m]


def check_geometry_scale(ctx: Context) -> Iterator[Diagnostic]:
    wheels = ctx.data["wheels"]
    values: list[tuple[PathKey, Any]] = [(("wheels", "radius"), wheels.get("radius")),
                                         (("wheels", "track_width"), wheels.get("track_width"))]
    shaft = wheels.get("driveshaft")
    if isinstance(shaft, dict):
        values += [(("wheels", "driveshaft", k), shaft.get(k)) for k in ("x", "y")]
    for path, value in values:
        if isinstance(value, int | float) and 0 < value < MIN_LENGTH:
            yield ctx.error(path, f"{value:g} m is below {MIN_LENGTH * 1000:g} mm, too small "
                            "for a wheel geometry value; give it in metres, or remove the key "
                            "to use the URDF value")
    angle = wheels.get("mecanum_angle")
    # The kinematics refuses these too, but only after dividing by tan(angle), which is 0.0
    # for subnormal angles: decide here, before it runs.
    problem = drives.Mecanum.angle_problem(angle) if isinstance(angle, int | float) else ""
    if problem:
        yield ctx.error(("wheels", "mecanum_angle"), problem)


def check_packages(ctx: Context) -> Iterator[Diagnostic]:
    base = ctx.doc.file.parent
    for name, rel in ctx.data["urdf"]["packages"].items():
        try:
            exists = (base / rel).is_dir()
        except OSError as exc:  # e.g. a name longer than the file system allows
            yield ctx.error(("urdf", "packages", name), f"directory {rel[:100]!r} of package "
                            f"{name!r} cannot be used: {exc.strerror}")
            continue
        if not exists:
            yield ctx.error(("urdf", "packages", name), f"directory {rel!r} of package {name!r} "
                            "does not exist (paths are relative to this file)")


CHECKS: tuple[Check, ...] = (
    check_base_link,
    check_root_inertia,
    check_joints_exist,
    check_roles,
    check_names,
    check_postures,
    check_safety,
    check_second_encoders,
    check_nominal_posture,
    check_sim_performance,
    check_twist_limits,
    check_motion_limits,
    check_hardware_parameters,
    check_geometry_scale,
)


def check(doc: SourceDoc, data: dict[str, Any], facts: UrdfFacts) -> list[Diagnostic]:
    ctx = Context(doc, data, facts)
    return [d for c in CHECKS for d in c(ctx)]


def check_posture_geometry_keys(ctx: Context) -> Iterator[Diagnostic]:
    """With wheels.kinematics: posture the controller's J(q) comes from the URDF chains: a
    declared constant geometry would be checked against one posture and then never used."""
    wheels = ctx.data.get("wheels", {})
    if wheels.get("kinematics") != "posture":
        return
    for key in ("driveshaft", "track_width"):
        if key in wheels:
            yield ctx.error(("wheels", key), "does not apply with kinematics: "
                            "posture (J(q) comes from the URDF chains at the measured posture); "
                            "remove it", key=True)


def check_before_urdf(doc: SourceDoc, data: dict[str, Any]) -> list[Diagnostic]:
    """Checks that need no URDF (run even when the URDF cannot be loaded)."""
    ctx = Context(doc, data, UrdfFacts("", "", {}, {}, ""))
    return [*check_packages(ctx), *check_posture_geometry_keys(ctx)]

