"""Stage 2c — semantic checks of the hardware section: the profile, the motor table and the
rules of the plugin that will read the generated <ros2_control> tag.

Each check is a small generator of diagnostics at the line of the offending value; `check`
runs all of them. The rules are data in generator/model/hardware.py (the plugin's source is
cited there); this module only locates the values and words the messages.
"""

from __future__ import annotations

import difflib
import functools
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from generator.base.diagnostics import Diagnostic
from generator.model import hardware as hw
from generator.model.robot import hardware_motors
from generator.source.load import PathKey, SourceDoc
from generator.source.urdf import UrdfFacts
from generator.validate.checks import Context, joint_paths

SECTION = ("hardware",)


@dataclass(frozen=True)
class HardwareContext(Context):
    """The context of the hardware checks, with the motors and the motor table that several
    of them read, each worked out once."""

    @cached_property
    def motors(self) -> tuple[hw.Motor, ...]:
        """The motor joints (those missing from the URDF are reported by checks.py already)."""
        return tuple(m for m in hardware_motors(self.data) if m.name in self.facts.joints)

    @cached_property
    def table(self) -> hw.Table:
        return hw.table(self.data["hardware"], self.motors, tuple(self.data["distributors"]),
                        self.facts.joints)


HardwareCheck = Callable[[HardwareContext], Iterator[Diagnostic]]


def _profile(ctx: Context) -> hw.Profile:
    return hw.PROFILES[ctx.data["hardware"]["profile"]]


def _given(ctx: Context, path: PathKey) -> bool:
    return ctx.doc.get(path) is not None


def _at(ctx: Context, *paths: PathKey) -> tuple[PathKey, bool]:
    """(path, at its key?) of the first of `paths` written in the file; else the nearest
    written section above the first (the message names the key to add there), or the top-level
    section itself when the file has none of it."""
    for path in paths:
        if _given(ctx, path):
            return path, True
    first = paths[0]
    for n in range(len(first) - 1, 0, -1):
        if _given(ctx, first[:n]):
            return first[:n], True
    return first[:1], False


def _plugin_rule(check: HardwareCheck) -> HardwareCheck:
    """A rule of the plugin that reads the motor table: run only for a profile whose tag
    carries it (a mock or Gazebo description never hears of the pi3hat plugin)."""
    @functools.wraps(check)
    def run(ctx: HardwareContext) -> Iterator[Diagnostic]:
        if _profile(ctx).motor_table:
            yield from check(ctx)
    return run


def _value_at(ctx: Context, joint: str, *keys: str) -> PathKey:
    """Where a merged motor value is written: the motor's own entry, else motor_defaults."""
    own: PathKey = ("hardware", "motors", joint, *keys)
    return own if _given(ctx, own) else ("hardware", "motor_defaults", *keys)


def _names(items: list[str], most: int = 6) -> str:
    shown = ", ".join(items[:most])
    return shown + (f" and {len(items) - most} more" if len(items) > most else "")


# --- the profile ---------------------------------------------------------------------------

def check_profile(ctx: HardwareContext) -> Iterator[Diagnostic]:
    h, profile = ctx.data["hardware"], _profile(ctx)
    iset = hw.interface_set(h)
    where, _ = _at(ctx, ("hardware", "interfaces"), ("hardware", "profile"))
    if profile.custom_plugin and not h["custom"].get("plugin"):
        at, at_key = _at(ctx, ("hardware", "custom"), ("hardware", "profile"))
        yield ctx.error(at, "the custom profile needs its plugin: set hardware.custom.plugin "
                        "to the pluginlib name (pkg/Class)", key=at_key)
    if iset.name in profile.refuses:
        yield ctx.error(where, f"the {profile.name} profile cannot drive the {iset.name} "
                        f"interface set: {profile.refuses[iset.name]}")
    missing = hw.unprovided(profile, hw.claims(iset, ctx.motors,
                                               tuple(ctx.data["distributors"])))
    if missing:
        names = [c.full for c in missing]
        yield ctx.error(where, f"the {profile.name} profile cannot provide {len(names)} "
                        f"interface(s) the {iset.name} interface set claims: {_names(names)} "
                        f"(its plugin exports only {', '.join(profile.joint_commands or ())} "
                        "commands and states of joints); use `interfaces: sim`")


def check_mock_dynamics(ctx: HardwareContext) -> Iterator[Diagnostic]:
    """mock_components/GenericSystem::prepare_command_mode_switch with calculate_dynamics:
    each joint needs exactly one of its position/velocity/acceleration commands."""
    if not ctx.data["hardware"]["mock"]["calculate_dynamics"]:
        return
    iset = hw.interface_set(ctx.data["hardware"])
    at: PathKey = ("hardware", "mock", "calculate_dynamics")
    modes = ("position", "velocity", "acceleration")
    for motor in ctx.motors:
        commands = iset.wheel_commands if motor.wheel else iset.joint_commands
        count = sum(c in modes for c in commands)
        if count > 1:
            yield ctx.error(at, f"with calculate_dynamics GenericSystem refuses the {iset.name} "
                            f"interface set (\"Got multiple ({count}) starting interfaces for "
                            f"joint '{motor.name}' - this is not supported!\"); set it to false")
            return
        if count == 0:
            yield ctx.error(at, f"with calculate_dynamics GenericSystem refuses joint "
                            f"{motor.name!r}, commanded by {', '.join(commands)} only (\"has to "
                            "have 'position', 'velocity', or 'acceleration' interface!\"); set "
                            "it to false")
            return


def check_sim_set_drops(ctx: HardwareContext) -> Iterator[Diagnostic]:
    if not hw.interface_set(ctx.data["hardware"]).sim:
        return
    for key, what in (("second_encoder_joints", "second-encoder"),
                      ("distributors", "distributor")):
        if ctx.data[key]:
            yield ctx.warning((key,), f"the sim interface set has no {what} interfaces (Gazebo "
                              f"and the sim mock cannot provide them): the controller claims "
                              f"none and publishes no {what} values")


# --- the motor table -----------------------------------------------------------------------

def check_table_keys(ctx: HardwareContext) -> Iterator[Diagnostic]:
    motors = [m.name for m in ctx.motors]
    listed = {name for _, name, _ in joint_paths(ctx)}
    for name in ctx.data["hardware"]["motors"]:
        if name not in listed:
            near = difflib.get_close_matches(name, motors, n=1, cutoff=0.6)
            hint = f"; did you mean {near[0]!r}?" if near else \
                "; list it under joints (or wheels.joints) first"
            yield ctx.warning(("hardware", "motors", name), f"{name!r} is not a motor joint "
                              f"(a wheel or an entry of joints), its settings are not used"
                              f"{hint}", key=True)
    for name in ctx.data["hardware"]["distributors"]:
        if name not in ctx.data["distributors"]:
            yield ctx.error(("hardware", "distributors", name), f"{name!r} is not in "
                            "distributors; add it there or remove this entry", key=True)
    if "id" in (ctx.data["hardware"].get("motor_defaults") or {}):
        yield ctx.error(("hardware", "motor_defaults", "id"), "ids are unique per motor; move "
                        "id into each hardware.motors.<joint>", key=True)


def check_table_complete(ctx: HardwareContext) -> Iterator[Diagnostic]:
    """The pi3hat profile writes every motor's params: each must be known."""
    table = ctx.table
    absent = [m.joint for m in table.motors if not _given(ctx, ("hardware", "motors", m.joint))]
    if absent:
        at, key = _at(ctx, ("hardware", "motors"), ("hardware", "profile"))
        yield ctx.error(at, f"the pi3hat profile needs the id and bus of every motor; add "
                        f"hardware.motors.<joint>: {{id: ..., bus: ...}} for {_names(absent)} "
                        "(or choose `profile: mock` until the motor table is known)", key=key)
    shared = [k for k in hw.REQUIRED_MOTOR_KEYS[2:]
              if table.motors and all(k in m.missing() for m in table.motors)]
    if shared:
        at, key = _at(ctx, ("hardware", "motor_defaults"), ("hardware", "motors"),
                      ("hardware", "profile"))
        yield ctx.error(at, f"every motor needs {', '.join(shared)} for the pi3hat profile; "
                        "set them in hardware.motor_defaults (or per motor)", key=key)
    for m in table.motors:
        missing = [k for k in m.missing() if k not in shared]
        if missing and m.joint not in absent:
            yield ctx.error(("hardware", "motors", m.joint), f"motor {m.joint} needs "
                            f"{', '.join(missing)} for the pi3hat profile", key=True)
        if m.limits.max_effort is None:
            at, key = _at(ctx, ("hardware", "motors", m.joint), ("hardware", "motors"))
            yield ctx.error(at, f"joint {m.joint} has no URDF effort limit: set hardware.motors."
                            f"{m.joint}.limits.max_effort (the plugin clamps the feed-forward "
                            "torque to max_effort, so 0 would zero it)", key=True)
    for d in table.distributors:
        if d.id is None:
            at, key = _at(ctx, ("hardware", "distributors", d.name),
                          ("hardware", "distributors"), ("hardware", "profile"))
            yield ctx.error(at, f"distributor {d.name} needs its CAN id for the pi3hat profile: "
                            f"hardware.distributors.{d.name}: {{id: ...}} (mjbots power_dist "
                            "ships with id 32)", key=True)


def check_ids(ctx: HardwareContext) -> Iterator[Diagnostic]:
    """The plugin maps id -> bus for every <joint> and throws for a repeated id (on any bus:
    replies are matched by id alone)."""
    seen: dict[int, str] = {}
    owners: list[tuple[str, Any, PathKey]] = []
    for m in ctx.table.motors:
        owners.append((f"motor {m.joint}", m.id, _value_at(ctx, m.joint, "id")))
    for d in ctx.table.distributors:
        owners.append((f"distributor {d.name}", d.id, ("hardware", "distributors", d.name, "id")))
    for owner, ident, path in owners:
        if ident is None:
            continue
        if ident in seen:
            yield ctx.error(path, f"id {ident} of {owner} is also the id of {seen[ident]}; ids "
                            "must be unique on the pi3hat, across buses and distributors")
        else:
            seen[ident] = owner


def check_distributor_bus(ctx: HardwareContext) -> Iterator[Diagnostic]:
    for d in ctx.table.distributors:
        if d.bus != hw.DISTRIBUTOR_BUS:
            yield ctx.error(("hardware", "distributors", d.name, "bus"), f"distributors must be "
                            f"on bus {hw.DISTRIBUTOR_BUS} (the plugin throws \"The distributor "
                            f"have to stay on bus 5\"); got {d.bus}")


def check_transmissions(ctx: HardwareContext) -> Iterator[Diagnostic]:
    reported: set[PathKey] = set()
    for m in ctx.table.motors:
        if m.values["transmission"] == 0.0:
            path = _value_at(ctx, m.joint, "transmission")
            if path not in reported:
                reported.add(path)
                yield ctx.error(path, "a transmission of 0: the plugin divides by it "
                                "(actuator_trasmission); give motor turns per joint turn, "
                                "e.g. 9.0")


def check_second_encoder_settings(ctx: HardwareContext) -> Iterator[Diagnostic]:
    h = ctx.data["hardware"]
    second = set(ctx.data["second_encoder_joints"])
    for name, entry in h["motors"].items():
        if "second_encoder" in entry and name not in second:
            yield ctx.error(("hardware", "motors", name, "second_encoder"), f"{name} is not in "
                            "second_encoder_joints; add it there or remove second_encoder",
                            key=True)
        if "resolutions" in entry and name not in second:
            for key in entry["resolutions"]:
                if key.startswith("second_encoder_") and entry["resolutions"][key]:
                    yield ctx.error(("hardware", "motors", name, "resolutions", key),
                                    f"{name} has no second encoder (not in "
                                    "second_encoder_joints); remove this resolution")
    if not _profile(ctx).motor_table:
        return
    for i, name in enumerate(ctx.data["second_encoder_joints"]):
        enc = hw.merged(h, name).get("second_encoder", {})
        missing = [k for k in ("source", "transmission") if k not in enc]
        if missing:
            yield ctx.error(("second_encoder_joints", i), f"second-encoder joint {name} has no "
                            f"second_encoder {' or '.join(missing)}: set hardware.motors.{name}."
                            "second_encoder (or motor_defaults.second_encoder): {source: 0|1|2, "
                            "transmission: encoder turns per joint turn}")


def check_limits(ctx: HardwareContext) -> Iterator[Diagnostic]:
    """Driver limits are the last safety net: never looser than the URDF's."""
    for m in ctx.table.motors:
        fact = ctx.facts.joints.get(m.joint)
        lim = fact.limits if fact else None
        if fact is None:
            continue
        lo, hi = (lim.lower, lim.upper) if fact.bounded and lim else (None, None)
        # (key, driver value, URDF value, +1: the driver must stay below it / -1: above)
        rows = [("min_position", m.limits.min_position, lo, -1, "below the URDF lower limit"),
                ("max_position", m.limits.max_position, hi, 1, "above the URDF upper limit"),
                ("max_velocity", m.limits.max_velocity, lim.velocity if lim else None, 1,
                 "above the URDF velocity limit"),
                ("max_effort", m.limits.max_effort, lim.effort if lim else None, 1,
                 "above the URDF effort limit")]
        for key, value, urdf, sign, words in rows:
            if f"limits.{key}" not in m.given or value is None or not urdf:
                continue
            if sign * (value - urdf) > 1e-12:
                yield ctx.error(_value_at(ctx, m.joint, "limits", key), f"{value:g} is {words} "
                                f"{urdf:g} of joint {m.joint}: the driver would allow what the "
                                "model forbids; use a value inside it, or remove the key to use "
                                "the URDF limit")
        low, high = m.limits.min_position, m.limits.max_position
        if low != 0.0 and high != 0.0 and low >= high:
            yield ctx.error(_value_at(ctx, m.joint, "limits", "max_position"), f"max_position "
                            f"{high:g} is not above min_position {low:g} of joint {m.joint}")
        for key, value, urdf in (("min_position", low, lo), ("max_position", high, hi)):
            if value == 0.0 and (urdf is not None or f"limits.{key}" in m.given):
                at, at_key = _at(ctx, _value_at(ctx, m.joint, "limits", key),
                                 ("hardware", "motors", m.joint))
                yield ctx.warning(at, f"{key} of joint {m.joint} is 0, which the plugin treats "
                                  f"as no limit (moteus nan); set hardware.motors.{m.joint}."
                                  f"limits.{key} just inside it (e.g. 0.001) to keep the limit",
                                  key=at_key)


def check_resolutions(ctx: HardwareContext) -> Iterator[Diagnostic]:
    """Never a claimed interface with resolution 0: the plugin would not export it and the
    controller's activation would fail."""
    table = ctx.table
    claimed = hw.claims(table.iset, ctx.motors, tuple(ctx.data["distributors"]))
    wanted = {(c.component, c.interface) for c in claimed if not c.command}
    for m in table.motors:
        for rows, component in ((hw.MOTOR_RESOLUTIONS, m.joint),
                                (hw.SECOND_ENCODER_RESOLUTIONS, f"{m.joint}_second_encoder")):
            for key, param, state, _ in rows:
                if m.resolutions[param] == 0 and (component, state) in wanted:
                    yield ctx.error(_value_at(ctx, m.joint, "resolutions", key),
                                    f"the controller claims {component}/{state}, which the "
                                    f"plugin exports only with a non-zero {param}; use 8, 16, "
                                    "32 or 64")
    for d in table.distributors:
        for key, bits in d.resolutions.items():
            if bits == 0 and (d.name, key) in wanted:
                yield ctx.error(("hardware", "distributors", d.name, "resolutions", key),
                                f"the controller claims {d.name}/{key}, which the plugin "
                                "exports only with a non-zero resolution; use 8, 16, 32 or 64")


def check_distributor_joints(ctx: HardwareContext) -> Iterator[Diagnostic]:
    """On Jazzy every <joint> of the tag must be a URDF joint that is not fixed: the
    generated macro adds a continuous joint for a distributor the URDF does not have."""
    for i, name in enumerate(ctx.data["distributors"]):
        fact = ctx.facts.joints.get(name)
        if fact is not None and fact.type == "fixed":
            yield ctx.error(("distributors", i), f"distributor {name} is a fixed joint in the "
                            "URDF, which ros2_control refuses for a <joint> of the tag (\"Fixed "
                            "joints do not make sense in ros2_control\"); make it continuous or "
                            "remove it from the URDF (the generated macro then adds one)")
        elif fact is None and hw.distributor_link(name) in ctx.facts.links:
            yield ctx.error(("distributors", i), f"the generated macro adds joint {name} with "
                            f"link {hw.distributor_link(name)}, which the URDF already has; "
                            "rename the link or add the joint to the URDF yourself")


CHECKS: tuple[HardwareCheck, ...] = (
    check_profile,
    check_mock_dynamics,
    check_sim_set_drops,
    check_table_keys,
    _plugin_rule(check_table_complete),
    _plugin_rule(check_ids),
    _plugin_rule(check_distributor_bus),
    _plugin_rule(check_transmissions),
    check_second_encoder_settings,
    _plugin_rule(check_limits),
    _plugin_rule(check_resolutions),
    _plugin_rule(check_distributor_joints),
)


def check(doc: SourceDoc, data: dict[str, Any], facts: UrdfFacts) -> list[Diagnostic]:
    return checked(doc, data, facts)[0]


def checked(doc: SourceDoc, data: dict[str, Any], facts: UrdfFacts) \
        -> tuple[list[Diagnostic], tuple[tuple[hw.Motor, ...], hw.Table] | None]:
    """`check`'s diagnostics, and the motor table with the motors it is of when a check made
    it (robot.build takes it instead of making it again)."""
    ctx = HardwareContext(doc, data, facts)
    found = [d for c in CHECKS for d in c(ctx)]
    made = ctx.__dict__.get("table")  # a cached_property, set once read
    return found, (ctx.motors, made) if made is not None else None
