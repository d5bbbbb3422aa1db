"""`mulinex-gen import-hardware`: the hardware section of a description from an existing
<ros2_control> tag of the pi3hat plugin (a URDF or xacro; today's param names or those of
the plugin before its rewrite, renamed by RENAMES with one note each).

Every param of the tag lands in hardware.pi3hat / motor_defaults / motors / distributors,
or is reported: old names without a counterpart today, params mulinex-gen never
writes (the *_error resolutions carry over between motors in the plugin) and joints the
description does not command. The robot.yaml keeps everything outside `hardware:`; inside
it, the imported keys replace theirs and the other keys (system_name, sim_gains, ...) stay.

Also home of the hardware lines `new` and `import-params` write into a fresh description.
"""

from __future__ import annotations

import difflib
import math
import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from generator.base.errors import MulinexError
from generator.integrate.description_view import Item, yaml_value
from generator.model import hardware as hw
from generator.model.robot import hardware_motors
from generator.source.load import SourceDoc, UrdfLoadError, expand_urdf
from generator.source.schema import with_defaults
from generator.source.urdf import UrdfParseError, parse_urdf

# pi3hat joint param -> description key (dots: nested); the inverse of hardware.MOTOR_PARAMS
MOTOR_KEYS = {"KP": "kp", "KD": "kd", "KI": "ki", "ilimit": "ilimit",
              "iratelimit": "iratelimit", "max_position_slip": "max_position_slip",
              "max_velocity_slip": "max_velocity_slip",
              "enable_motor_temperature": "enable_motor_temperature",
              "actuator_trasmission": "transmission", "position_offset": "position_offset",
              "min_pos_limit": "limits.min_position", "max_pos_limit": "limits.max_position",
              "max_velocity": "limits.max_velocity", "max_effort": "limits.max_effort"}


@dataclass(frozen=True)
class Rename:
    """A param of the plugin before its rewrite (Nov-Dec 2025, commit 9143731 "clean old
    interface" and after), read in that plugin's source and its set_motor_params.py."""

    old: str
    new: str | None  # today's param; None: today's plugin has no counterpart
    meaning: str  # in the old plugin, with its unit
    scale: float = 1.0  # old unit -> today's unit
    angle: bool = False  # wrapped to [-180, 180] degrees: the same rotation


# One row per old name: the importer renames with it and its notes quote it.
RENAMES: tuple[Rename, ...] = (
    Rename("motor_transmission", "actuator_trasmission", "motor turns per joint turn"),
    Rename("sec_enc_transmission", "second_encoder_trasmission",
           "second-encoder turns per joint turn, 0: no second encoder"),
    Rename("p_lim_max", "max_pos_limit", "upper joint position limit [rad], 0: none"),
    Rename("p_lim_min", "min_pos_limit", "lower joint position limit [rad], 0: none"),
    Rename("p_offset", "position_offset", "added to the measured joint position [rad]"),
    Rename("max_vel", "max_velocity",
           "joint velocity limit [rad/s] (servo.max_velocity, written by set_motor_params.py), "
           "0: none"),
    Rename("max_torque", "max_effort",
           "joint torque limit [Nm]; the old plugin sent it over the transmission as moteus "
           "maximum_torque (bounding the whole torque), today's clamps the feed-forward "
           "torque to it"),
    Rename("i_limit", "ilimit",
           "integrator limit [Nm] at the joint (servo.pid_position.ilimit, written by "
           "set_motor_params.py)"),
    Rename("main_timeout", "timeout_ns", "pi3hat cycle timeout [ns]"),
    Rename("can_timeout", "min_tx_wait_ns", "pi3hat minimum CAN transmit wait [ns]"),
    Rename("rcv_timeout", "rx_extra_wait_ns", "pi3hat extra receive wait [ns]"),
    Rename("attitude", "request_attitude", "1: read the pi3hat IMU's attitude"),
    *(Rename(f"b2imu_{axis}", f"mounting_deg_{axis}",
             f"IMU mounting {axis} [rad] (Eigen::AngleAxis; today in degrees, wrapped to "
             "+-180)", 180 / math.pi, angle=True)
      for axis in ("roll", "pitch", "yaw")),
    *(Rename(f"b2imu_pos_{axis}", None,
             f"IMU position along the base's {axis} axis [m], read only by its commented-out "
             "acceleration correction") for axis in "xyz"),
    Rename("acc_correction", None,
           "switch adding gravity back to the IMU acceleration in its own IMU processing "
           "(today's plugin passes the pi3hat's attitude on as it is)"),
)
# the old plugin read these only with attitude 1
ATTITUDE_ONLY = {row.old for row in RENAMES if row.old.startswith("b2imu_")} | {"acc_correction"}
OLD_NAMES = {row.old: row for row in RENAMES}
MOTOR_DESCRIPTION_KEYS = MOTOR_KEYS | {"second_encoder_trasmission": "second_encoder.transmission"}
# 0 is the plugin's "no limit": left out, the description's default (the URDF limit) applies
ZERO_IS_NONE = {"limits.min_position", "limits.max_position", "limits.max_velocity"}
IGNORED_PARAMS = {"type", "id", "bus", "second_encoder_source", "second_encoder_trasmission"}
SECOND_ENCODER_PARAMS = {param for _, param, _, _ in hw.SECOND_ENCODER_RESOLUTIONS}
# the description's defaults of the motor keys (the limits default to the URDF's)
DESCRIPTION_DEFAULTS = {key: default for key, _, default in hw.MOTOR_PARAMS
                        if default is not None}
NEVER_WRITTEN = {"position_error_res", "velocity_error_res", "torque_error_res",
                 "switch_state", "lock_time", "boot_time"}
# the keys import-hardware owns inside `hardware:` (the others are kept as they are)
IMPORTED_KEYS = ("profile", "pi3hat", "motor_defaults", "motors", "distributors")


class HardwareImportError(MulinexError):
    """The file holds no <ros2_control> tag to import."""


@dataclass(frozen=True)
class Imported:
    block: str  # the new `hardware:` section, YAML text
    unmapped: tuple[str, ...]  # what could not be mapped, one line each
    notes: tuple[str, ...]


def fresh_description_items(sim: bool) -> tuple[Item, ...]:
    """The hardware lines of a description written by `new` or `import-params`: the motor
    table is not known yet, so the robot runs on mock hardware until it is."""
    if sim:
        return (Item("profile", '"gazebo"', "sim: velocity wheels, effort joints"),)
    return (Item("profile", '"mock"', "until hardware.motors is filled (mulinex-gen "
                 "import-hardware reads an existing <ros2_control> tag); then \"pi3hat\""),
            Item("interfaces", '"pi3hat"', "pi3hat/moteus interfaces"))


def _tag(xml: str, system: str | None) -> ET.Element:
    root = ET.fromstring(xml)
    tags = root.findall("ros2_control") if root.tag == "robot" else []
    if root.tag == "ros2_control":
        tags = [root]
    if system is not None:
        tags = [t for t in tags if t.get("name") == system]
    pi3hat = [t for t in tags if (t.findtext("hardware/plugin") or "").strip()
              == hw.PI3HAT_PLUGIN]
    chosen = pi3hat or tags
    if not chosen:
        named = f" named {system!r}" if system else ""
        raise HardwareImportError(f"no <ros2_control> tag{named} in the file")
    return chosen[0]


def _params(element: ET.Element) -> dict[str, str]:
    return {p.get("name", "").strip(): (p.text or "").strip() for p in element.findall("param")}


def _number(text: str) -> float | int | None:
    try:
        value = float(text)
    except ValueError:
        return None
    return int(value) if value.is_integer() and "." not in text and "e" not in text.lower() \
        else value


def _hardware_params(params: Mapping[str, str], unmapped: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name, text in params.items():
        value = _number(text)
        if name not in hw.PI3HAT_HARDWARE_PARAMS:
            unmapped.append(_why(f"<hardware> param {name}", "the plugin's on_init throws for "
                                 "it"))
        elif value is None:
            unmapped.append(f"<hardware> param {name}: {text!r} is not a number")
        elif name == "request_attitude":
            out[name] = bool(value)
        elif name.startswith("mounting_deg_"):
            out[name] = float(value)
        else:
            out[name] = int(value)
    return out


def _why(what: str, otherwise: str) -> str:
    return f"{what}: not a param of the pi3hat plugin ({otherwise})"


def _scaled(text: str, row: Rename) -> str:
    value = _number(text)
    if row.scale == 1.0 or value is None:
        return text
    scaled = float(value) * row.scale
    return repr(math.remainder(scaled, 360.0) if row.angle else scaled)


def _today(what: str, params: Mapping[str, str], renamed: Counter[str],
           unmapped: list[str]) -> dict[str, str]:
    """`params` under today's names: old names renamed (counted in `renamed`, for one note
    per name), those without a counterpart reported; a today's name the tag also gives
    wins over its old name."""
    out = {name: text for name, text in params.items() if name not in OLD_NAMES}
    unread = _number(params.get("attitude", "1")) == 0
    for name, text in params.items():
        row = OLD_NAMES.get(name)
        if row is None:
            continue
        if unread and name in ATTITUDE_ONLY:
            unmapped.append(f"{what} param {name}: not read by the old plugin (attitude is 0)")
            continue
        if row.new is None:
            unmapped.append(f"{what} param {name}: the old plugin's {row.meaning}; today's "
                            "plugin has no counterpart")
        elif row.new in out:
            unmapped.append(f"{what} param {name}: the plugin's old name of {row.new}, which "
                            "the tag also gives (that value is imported)")
        else:
            out[row.new] = _scaled(text, row)
            renamed[name] += 1
    return out


def _rename_notes(renamed: Counter[str]) -> list[str]:
    """One note per renamed old name, in the table's order."""
    notes = []
    for row in RENAMES:
        if renamed[row.old] and row.new is not None:
            key = MOTOR_DESCRIPTION_KEYS.get(row.new)
            home = f"motor key {key}" if key else f"hardware.pi3hat.{row.new}"
            scale = f", times {row.scale:.6g}" if row.scale != 1.0 else ""
            count = renamed[row.old]
            where = f"{count} joint{'s' if count > 1 else ''}" if key else "<hardware>"
            notes.append(f"old param {row.old} -> {row.new} ({home}{scale}; {where}): "
                         f"{row.meaning}")
    return notes


def _motor(name: str, params: Mapping[str, str], explicit: set[str], claimed: set[str],
           second: bool, urdf: Mapping[str, float], unmapped: list[str],
           notes: list[str]) -> dict[str, Any]:
    """The description keys of one motor (flat: `limits.max_velocity`), leaving out what
    equals the description's default (`urdf`: the limits the URDF gives); `explicit` are
    the params the tag sets for this joint (the rest is carried over)."""
    out: dict[str, Any] = {}
    for key in ("id", "bus"):
        value = _number(params.get(key, ""))
        if isinstance(value, int):
            out[key] = value
    source = _number(params.get("second_encoder_source", "-1"))
    encoder = _number(params.get("second_encoder_trasmission", "0"))
    if second and isinstance(source, int) and source in (0, 1, 2):
        out["second_encoder.source"] = source
    if second and encoder:
        out["second_encoder.transmission"] = float(encoder)
    if not second and isinstance(source, int) and source in (0, 1, 2):
        notes.append(f"joint {name}: second_encoder_source {source} left out (not in "
                     "second_encoder_joints)")
    defaults = {param: bits if state in claimed else 0
                for _, param, state, bits in hw.MOTOR_RESOLUTIONS}
    defaults |= {param: bits for _, param, _, bits in hw.SECOND_ENCODER_RESOLUTIONS}
    keys = {param: key for key, param, _, _ in
            (*hw.MOTOR_RESOLUTIONS, *(hw.SECOND_ENCODER_RESOLUTIONS if second else ()))}
    for param, text in params.items():
        value = _number(text)
        if param in IGNORED_PARAMS or (param in SECOND_ENCODER_PARAMS and not second):
            continue  # second-encoder resolutions of a joint without one are never read
        if param in MOTOR_KEYS:
            key = MOTOR_KEYS[param]
            if value is None:
                unmapped.append(f"joint {name} param {param}: {text!r} is not a number")
            elif key in ZERO_IS_NONE and value == 0:
                if key in urdf:
                    out[key] = Implicit(urdf[key])
                    if param in explicit:
                        notes.append(f"joint {name}: {param} 0 (no limit) left out: the URDF "
                                     "limit applies")
            elif key == "limits.max_effort" and value == 0 and param not in explicit:
                # never set: the plugin's parser default, not a calibration (older plugins
                # had no effort limit at all)
                if key in urdf:
                    out[key] = Implicit(urdf[key])
                    notes.append(f"joint {name}: the tag gives no max_effort (nor max_torque): "
                                 "the URDF effort limit applies")
            elif key == "enable_motor_temperature":
                out[key] = True if value else Implicit(False)
            else:
                default = urdf.get(key, DESCRIPTION_DEFAULTS.get(key))
                out[key] = Implicit(float(value)) if float(value) == default else float(value)
        elif param in keys:
            bits = int(value or 0)
            out[f"resolutions.{keys[param]}"] = Implicit(bits) if bits == defaults[param] \
                else bits
        elif param in NEVER_WRITTEN:
            unmapped.append(f"joint {name} param {param}: mulinex-gen does not write it (the "
                            "plugin never resets it to 0 for the motors after this one)")
        else:
            unmapped.append(_why(f"joint {name} param {param}", "ignored by it"))
    return out


def _distributor(name: str, params: Mapping[str, str], unmapped: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    claimed = set(hw.DISTRIBUTOR_STATES)
    for param, text in params.items():
        value = _number(text)
        if param in ("id", "bus") and isinstance(value, int):
            if param == "id" or value != hw.DISTRIBUTOR_BUS:
                out[param] = value
        elif param in dict(hw.DISTRIBUTOR_RESOLUTIONS):
            default = dict(hw.DISTRIBUTOR_RESOLUTIONS)[param] if param in claimed else 0
            if value != default:
                out[f"resolutions.{param}"] = int(value or 0)
        elif param in NEVER_WRITTEN:
            unmapped.append(f"distributor {name} param {param}: not written (the plugin parses "
                            "it into the state field)")
        elif param != "type":
            unmapped.append(f"distributor {name} param {param}: not a distributor param")
    return out


@dataclass(frozen=True)
class Implicit:
    """A motor's value that equals the description's default: written only when
    motor_defaults would otherwise give the motor another value."""

    value: Any


def _plain(value: Any) -> Any:
    return value.value if isinstance(value, Implicit) else value


def _shared(motors: dict[str, dict[str, Any]], key: str) -> Any:
    """The value of `key` most motors give explicitly, when more than half and at least two
    do."""
    values = Counter(repr(m[key]) for m in motors.values()
                     if key in m and not isinstance(m[key], Implicit))
    if not values:
        return None
    text, count = values.most_common(1)[0]
    if count < 2 or 2 * count <= len(motors):
        return None
    return next(m[key] for m in motors.values() if repr(m.get(key)) == text)


def _factor(motors: dict[str, dict[str, Any]]) \
        -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    """motor_defaults (values most motors share; second-encoder values: most of the motors
    that have one, as motor_defaults.second_encoder applies to those only) and each motor's
    overrides."""
    keys = sorted({k for m in motors.values() for k in m} - {"id", "bus"})
    encoders = {n: m for n, m in motors.items() if any(k.startswith("second_encoder.")
                                                        for k in m)}
    defaults = {}
    for key in keys:
        value = _shared(encoders if key.startswith("second_encoder.") else motors, key)
        if value is not None:
            defaults[key] = value
    own = {name: {k: _plain(v) for k, v in m.items()
                  if (k in defaults and repr(defaults[k]) != repr(_plain(v)))
                  or (k not in defaults and not isinstance(v, Implicit))}
           for name, m in motors.items()}
    return defaults, own


# the order of the keys of a motor in the schema (and in the written description)
KEY_ORDER = ("id", "bus", "transmission", "kp", "kd", "ki", "ilimit", "iratelimit",
             "position_offset", "max_position_slip", "max_velocity_slip",
             "enable_motor_temperature", "limits", "second_encoder", "resolutions")


SUB_ORDER = ("min_position", "max_position", "max_velocity", "max_effort", "source",
             *(key for key, _, _, _ in (*hw.MOTOR_RESOLUTIONS, *hw.SECOND_ENCODER_RESOLUTIONS)),
             *(key for key, _ in hw.DISTRIBUTOR_RESOLUTIONS), "transmission")


def _rank(key: str) -> tuple[int, int]:
    head, _, tail = key.partition(".")
    return (KEY_ORDER.index(head) if head in KEY_ORDER else len(KEY_ORDER),
            SUB_ORDER.index(tail) if tail in SUB_ORDER else -1)


def _nest(flat: Mapping[str, Any]) -> dict[str, Any]:
    """Flat keys (`limits.max_velocity`) as nested mappings, in the schema's order."""
    out: dict[str, Any] = {}
    for key, value in sorted(flat.items(), key=lambda kv: _rank(kv[0])):
        head, _, tail = key.partition(".")
        if tail:
            out.setdefault(head, {})[tail] = value
        else:
            out[head] = value
    return out


def _flow(value: Any) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_flow(v)}" for k, v in value.items()) + "}"
    return yaml_value(value)


KEEP_ORDER = ("profile", "interfaces", "system_name", "pi3hat", "mock", "custom", "sim_gains",
              "motor_defaults", "motors", "distributors")


def render_block(hardware: Mapping[str, Any], comment: str) -> str:
    lines = ["hardware:"]
    for key in sorted(hardware, key=lambda k: KEEP_ORDER.index(k) if k in KEEP_ORDER else 99):
        value = hardware[key]
        if key in ("motors", "distributors") and value:
            lines.append(f"  {key}:")
            lines += [f"    {name}: {_flow(entry)}" for name, entry in value.items()]
        elif key == "profile":
            lines.append(f"  profile: {yaml_value(value)}  # {comment}")
        else:
            lines.append(f"  {key}: {_flow(value)}")
    return "\n".join(lines) + "\n"


RESOLUTION_PARAMS = {param for _, param, _, _ in
                     (*hw.MOTOR_RESOLUTIONS, *hw.SECOND_ENCODER_RESOLUTIONS)}


def _queries(tag: ET.Element, notes: list[str]) -> bool:
    """Whether the tag's motors set query resolutions: the old plugin had none (its query
    format was fixed), so for its tags the description's defaults apply."""
    given = any(p.get("name", "").strip() in RESOLUTION_PARAMS for p in tag.iter("param"))
    if not given:
        notes.append("the tag sets no query resolution (the old plugin's format was fixed): "
                     "the description's defaults apply")
    return given


# What the plugin's one parser object per kind holds before the first joint: ActuatorConf's
# and QueryFormatInfo's defaults (elem_info_parsers.hpp); a param a joint leaves out keeps
# the value of the joint before.
MOTOR_CARRIED = {**{param: "0" for param in MOTOR_KEYS},
                 "second_encoder_trasmission": "0",
                 **{param: "0" for _, param, _, _ in
                    (*hw.MOTOR_RESOLUTIONS, *hw.SECOND_ENCODER_RESOLUTIONS)}}
# QueryFormatInfo takes these only when non-zero (a 0 never resets them)
EXTRAS = {param for _, param, _, _ in hw.SECOND_ENCODER_RESOLUTIONS}


class Carried:
    """The values one parser object of the plugin holds while it reads joint after joint."""

    def __init__(self, start: Mapping[str, str], extras: set[str]) -> None:
        self.values = dict(start)
        self.extras = extras
        self.last = ""

    def take(self, name: str, own: Mapping[str, str], notes: list[str]) -> dict[str, str]:
        """The params the plugin ends up with for this joint."""
        inherited = [k for k, v in self.values.items() if k not in own and _number(v) != 0
                     and self.last]
        for key, value in own.items():
            if key in self.values and not (key in self.extras and _number(value) == 0):
                self.values[key] = value
        if inherited:
            notes.append(f"joint {name} leaves out {', '.join(sorted(inherited))}: the plugin "
                         f"keeps the values of {self.last} (imported as such)")
        self.last = name
        return {**own, **self.values}


def _urdf_limits(doc: SourceDoc, data: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """Per joint, the limits the description defaults to (the URDF's): {} when the URDF
    cannot be read (then every imported limit is written)."""
    urdf = data["urdf"]
    base = doc.file.parent
    try:
        facts = parse_urdf(expand_urdf(base / urdf["file"], urdf["args"],
                                       {k: (base / v).resolve()
                                        for k, v in urdf["packages"].items()}))
    except (UrdfLoadError, UrdfParseError, KeyError, TypeError):
        return {}
    out: dict[str, dict[str, float]] = {}
    for name, fact in facts.joints.items():
        lim = fact.limits
        row: dict[str, float] = {}
        if fact.bounded and lim and lim.lower is not None and lim.upper is not None:
            row |= {"limits.min_position": lim.lower, "limits.max_position": lim.upper}
        if lim and lim.velocity:
            row["limits.max_velocity"] = lim.velocity
        if lim and lim.effort:
            row["limits.max_effort"] = lim.effort
        out[name] = row
    return out


def import_hardware(doc: SourceDoc, sources: Sequence[Path], args: Mapping[str, str],
                    packages: Mapping[str, Path], system: str | None,
                    joint_names: Mapping[str, str] | None = None) -> Imported:
    """The new hardware section of the description `doc` from the tags in `sources` (the
    robots keep legs and wheels in separate tags: each is its own plugin instance, so values
    carry over between the joints of one tag only; the first tag's <hardware> params are
    used); `joint_names` maps a tag's joint name to the description's."""
    renames = dict(joint_names or {})
    data = with_defaults(doc.data if isinstance(doc.data, dict) else {})
    tags = [_tag(expand_urdf(source, args, packages), system) for source in sources]
    tag = tags[0]
    unmapped: list[str] = []
    notes: list[str] = []
    plugin = (tag.findtext("hardware/plugin") or "").strip()
    if plugin != hw.PI3HAT_PLUGIN:
        notes.append(f"the tag's plugin is {plugin!r}, not {hw.PI3HAT_PLUGIN}: its params were "
                     "read with the pi3hat plugin's names")
    hardware_section = tag.find("hardware")
    renamed: Counter[str] = Counter()
    given = _params(hardware_section) if hardware_section is not None else {}
    pi3hat = _hardware_params(_today("<hardware>", given, renamed, unmapped), unmapped)
    motors = hardware_motors(data)
    by_name = {m.name: m for m in motors}
    claims = hw.claims(hw.INTERFACE_SETS["pi3hat"], motors, tuple(data["distributors"]))
    states: dict[str, set[str]] = {}
    for c in claims:
        states.setdefault(c.component, set()).add(c.interface)
    limits = _urdf_limits(doc, data)
    found: dict[str, dict[str, Any]] = {}
    distributors: dict[str, dict[str, Any]] = {}
    for other, source in zip(tags[1:], sources[1:], strict=True):
        section = other.find("hardware")
        if section is not None and _params(section) != given:
            notes.append(f"the <hardware> params of {source.name} differ from the first tag's, "
                         "which are used")
    tag_joints = {j.get("name") for t in tags for j in t.findall("joint")}
    seen: set[str] = set()
    for tag in tags:
        _import_joints(tag, data, renames, seen, found, distributors, by_name, motors,
                       tag_joints, states, limits, renamed, unmapped, notes)
    for written in renames:  # --joint names the tag does not have
        unmapped.append(f"--joint {written}={renames[written]}: the tag has no joint {written}")
    return _section(doc, data, motors, found, distributors, pi3hat, sources, tags[0],
                    unmapped, renamed, notes)


def _import_joints(tag: ET.Element, data: Mapping[str, Any], renames: dict[str, str],
                   seen: set[str], found: dict[str, dict[str, Any]],
                   distributors: dict[str, dict[str, Any]], by_name: Mapping[str, hw.Motor],
                   motors: Sequence[hw.Motor], tag_joints: set[str | None],
                   states: Mapping[str, set[str]], limits: Mapping[str, dict[str, Any]],
                   renamed: Counter[str], unmapped: list[str], notes: list[str]) -> None:
    """The <joint>s of one tag: one parser chain (the plugin carries values from one joint
    to the next within a tag)."""
    motor_chain = Carried(MOTOR_CARRIED, EXTRAS)
    distributor_chain = Carried({k: "0" for k, _ in hw.DISTRIBUTOR_RESOLUTIONS}, set())
    queries = _queries(tag, notes)
    for joint in tag.findall("joint"):
        written = joint.get("name", "")
        name = renames.pop(written, written)
        if name != written:
            notes.append(f"joint {written} of the tag read as {name} (--joint)")
        if name in seen:
            unmapped.append(f"joint {name}: in more than one tag; the first one is used")
            continue
        seen.add(name)
        own = _today(f"joint {name}", _params(joint), renamed, unmapped)
        if own.get("type") == "power_dist":
            params = distributor_chain.take(name, own, notes)
            if name not in data["distributors"]:
                unmapped.append(f"distributor {name}: not in the description's distributors "
                                "(add it there)")
            distributors[name] = _nest(_distributor(name, params, unmapped))
            continue
        params = {k: v for k, v in motor_chain.take(name, own, notes).items()
                  if queries or k not in RESOLUTION_PARAMS}
        if name not in by_name:
            near = difflib.get_close_matches(name, [m.name for m in motors
                                                    if m.name not in tag_joints], n=1,
                                             cutoff=0.6)
            hint = f"; if it is {near[0]}, add --joint {name}={near[0]}" if near else \
                " (add it to joints or wheels.joints)"
            unmapped.append(f"joint {name}: not a motor of the description{hint}")
        else:
            found[name] = _motor(name, params, set(own), states.get(name, set()),
                                 by_name[name].second_encoder, limits.get(name, {}), unmapped,
                                 notes)


def _section(doc: SourceDoc, data: Mapping[str, Any], motors: Sequence[hw.Motor],
             found: dict[str, dict[str, Any]], distributors: dict[str, dict[str, Any]],
             pi3hat: dict[str, Any], sources: Sequence[Path], tag: ET.Element,
             unmapped: list[str], renamed: Counter[str], notes: list[str]) -> Imported:
    """The hardware section written from what the tags gave."""
    missing = [m.name for m in motors if m.name not in found]
    if missing:
        notes.append(f"motors of the description without a <joint> in the tag: "
                     f"{', '.join(missing)}")
    defaults, overrides = _factor({m.name: found[m.name] for m in motors if m.name in found})
    old = dict(doc.data.get("hardware") or {}) if isinstance(doc.data, dict) else {}
    section = {k: v for k, v in old.items() if k not in IMPORTED_KEYS}
    section["profile"] = "pi3hat"
    if pi3hat:
        section["pi3hat"] = pi3hat
    if defaults:
        section["motor_defaults"] = _nest(defaults)
    section["motors"] = {name: _nest(entry) for name, entry in overrides.items()}
    if distributors:
        section["distributors"] = distributors
    names = ", ".join(s.name for s in sources)
    comment = f"imported from {names} (<ros2_control name=\"{tag.get('name', '')}\">)"
    return Imported(render_block(section, comment), tuple(unmapped),
                    (*_rename_notes(renamed), *notes))


def replace_block(text: str, doc: SourceDoc, block: str) -> str:
    """`text` (the description) with its top-level `hardware:` section replaced by `block`
    (inserted before the wheels/joints keys when there is none)."""
    lines = text.splitlines(keepends=True)
    data = doc.data if isinstance(doc.data, dict) else {}
    starts = sorted((doc.key_mark((k,)).line, k) for k in data)
    if "hardware" in data:
        first = doc.key_mark(("hardware",)).line
        later = [line for line, _ in starts if line > first]
        end = later[0] - 1 if later else len(lines)
        while end - 1 > first - 1 and lines[end - 1].lstrip().startswith("#"):
            end -= 1  # comments just above the next key belong to it
        return "".join(lines[:first - 1]) + block + "".join(lines[end:])
    after = [line for line, key in starts if key in ("wheels", "joints", "second_encoder_joints",
                                                      "distributors", "homing", "command",
                                                      "publish")]
    at = after[0] - 1 if after else len(lines)
    return "".join(lines[:at]) + block + "".join(lines[at:])
