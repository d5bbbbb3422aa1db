"""`mulinex-gen import-params`: a description from an existing omni_controller parameter file
(or a ros2_controllers diff_drive_controller / mecanum_drive_controller one: migrate_r2c).

The hand-written Mulinex controller is configured by a ROS parameter file
(`omni_controller: ros__parameters: {wheel_joints: ..., feet_type: ..., rest_duration: ...}`).
Every parameter of today's controller (rest/stand transitions, wheel_mode, velocity_lpf.*,
twist_max_*, safety.*) and of the seed's (homing_phases, homing_config) maps to a description
key; parameters this tool does not know are reported, never silently dropped.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from generator.base.errors import MulinexError
from generator.integrate import migrate_r2c
from generator.integrate.description_view import (
    DescriptionView,
    Item,
    modeline_for,
    relative,
    yaml_value,
)
from generator.integrate.hardware_import import fresh_description_items
from generator.model import drives
from generator.source.load import SourceDoc

# Seed parameters handled by _view (the README's parameter table and the generated ones).
KNOWN = frozenset({
    "wheel_joints", "joints", "distributor_names", "second_encoder_joints", "feet_type",
    "wheel_rad", "driveshaft_x", "driveshaft_y", "mecanum_angle", "track_width",
    "input_frequency", "BestEffort_QOS", "sim", "pub_odom", "pub_performance", "homing_phases",
    "homing_config", "twist_limits", "twist_max_x", "twist_max_y", "twist_max_z",
    "deadline_misses_to_inactive", "deadline_qos", "sim_kp", "sim_kd", "wheel_mode",
    "velocity_lpf", "joint_targets", "safety", "rest_duration", "stand_duration",
    "odometry", "odom_frame_id", "base_frame_id", "tf_frame_prefix", "enable_odom_tf",
    "odom_publish_rate", "on_stream_loss", "publish_rates",
    "wheel_saturation", "wheel_saturation_margin", "motion_limits",
    "type",  # the controller's plugin type (Jazzy spawners read it): the generated one's
})
# safety.* parameters with the same name in the description's safety section.
SAFETY = ("enabled", "temp_warning_threshold", "temp_critical_threshold",
          "temp_recovery_hysteresis", "battery_min_voltage", "volt_recovery_hysteresis",
          "ema_window_samples", "critical_strategy", "damping_duration", "heartbeat_timeout",
          "heartbeat_topic")
# the postures of today's controller: name -> what the posture ends with
TRANSITIONS = {"rest": "0.0  # rest ends passive (kp_scale 0), as in omni_controller",
               "stand": "1.0"}


class MigrationError(MulinexError):
    """The parameter file does not hold the controller's parameters."""


@dataclass(frozen=True)
class Imported:
    view: DescriptionView
    unknown: tuple[str, ...]  # dotted names of parameters that have no home
    notes: tuple[str, ...]


def _section(doc: SourceDoc, controller: str) -> dict[str, Any]:
    data = doc.data if isinstance(doc.data, dict) else {}
    for key in (controller, f"/{controller}", "/**"):
        section = data.get(key)
        if isinstance(section, dict) and isinstance(section.get("ros__parameters"), dict):
            return dict(section["ros__parameters"])
    keys = ", ".join(sorted(str(k) for k in data)) or "none"
    raise MigrationError(f"no `{controller}: ros__parameters:` section (top-level keys: {keys}); "
                       "pass --controller NAME")


def _update_rate(doc: SourceDoc) -> int | None:
    data = doc.data if isinstance(doc.data, dict) else {}
    cm = data.get("controller_manager", {})
    params = cm.get("ros__parameters", {}) if isinstance(cm, dict) else {}
    rate = params.get("update_rate") if isinstance(params, dict) else None
    return rate if isinstance(rate, int) and not isinstance(rate, bool) else None


def _flatten(value: Any, prefix: str) -> list[str]:
    if isinstance(value, dict) and value:
        return [n for k, v in value.items() for n in _flatten(v, f"{prefix}.{k}")]
    return [prefix]


def _num(params: Mapping[str, Any], key: str) -> str | None:
    value = params.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return yaml_value(float(value))


def _items(params: Mapping[str, Any], pairs: list[tuple[str, str, str]]) -> tuple[Item, ...]:
    """(seed key, description key, comment) -> items for the keys present."""
    out = []
    for seed, key, comment in pairs:
        if seed in params:
            out.append(Item(key, yaml_value(params[seed]), comment))
    return tuple(out)


# The pose odometry's parameters (a generated controller's; omni_controller has none):
# seed key -> the key of the description's odometry section.
ODOMETRY = (("odometry.source", "source"), ("odometry.wheel_rate_noise", "wheel_rate_noise"),
            ("odom_frame_id", "odom_frame_id"), ("base_frame_id", "base_frame_id"),
            ("tf_frame_prefix", "tf_frame_prefix"), ("enable_odom_tf", "enable_odom_tf"),
            ("odom_publish_rate", "publish_rate"))


def _flat(params: Mapping[str, Any], dotted: str) -> Any:
    node: Any = params
    for part in dotted.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return None
        node = node[part]
    return node


def _pose_odometry(params: Mapping[str, Any]) -> bool:
    """A generated controller with pose odometry wrote odometry.source; omni_controller's
    pub_odom is the TwistStamped ~/odom (the migration default)."""
    return _flat(params, "odometry.source") is not None


def _publish(params: Mapping[str, Any]) -> tuple[Item, ...]:
    items = _items(params, [("pub_odom", "odometry", "pub_odom"),
                            ("pub_performance", "performance", "pub_performance")])
    items += _rates(params)
    if not _pose_odometry(params):
        return items
    return tuple(Item(i.key, '"pose"', "pub_odom with odometry.source: nav_msgs/Odometry")
                 if i.key == "odometry" and params.get("pub_odom") else i for i in items)


def _rates(params: Mapping[str, Any]) -> tuple[Item, ...]:
    """A generated controller's publish_rates.<topic>: the ones below the controller rate (0 is
    every cycle, the description's default, and is left out)."""
    rates = params.get("publish_rates")
    if not isinstance(rates, Mapping):
        return ()
    given = [(k, v) for k, v in rates.items()
             if isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0]
    if not given:
        return ()
    text = "{" + ", ".join(f"{k}: {yaml_value(v)}" for k, v in given) + "}"
    return (Item("rates", text, "publish_rates.*: Hz"),)


def _stream_loss(params: Mapping[str, Any]) -> tuple[Item, ...]:
    """A generated controller's on_stream_loss as it is; omni_controller's behaviour otherwise
    (the robots' joystick expects INACTIVE after a twist stream loss)."""
    if "on_stream_loss" in params:
        return (Item("on_stream_loss", yaml_value(params["on_stream_loss"]), "on_stream_loss"),)
    return (Item("on_stream_loss", '"inactive"', "omni_controller's behaviour: INACTIVE until "
                 "~/activate_srv after a twist stream loss"),)


# omni_controller is a plain ControllerInterface, which the robots' bring-up loads: an imported
# configuration stays one (command.chainable: true is a choice for the description's author).
CHAINABLE = Item("chainable", "false", "omni_controller's plain controller; true: a "
                 "ChainableControllerInterface commanded through its reference interfaces")


def _odometry(params: Mapping[str, Any]) -> tuple[Item, ...]:
    if not _pose_odometry(params):
        return ()
    # base_frame_id is written resolved: urdf.base_link (the import's "base_link") is the default
    return tuple(Item(key, yaml_value(value), seed) for seed, key in ODOMETRY
                 if (value := _flat(params, seed)) is not None
                 and not (key == "base_frame_id" and value == "base_link"))


def _wheels(params: Mapping[str, Any], kind: drives.Drive | None) \
        -> tuple[tuple[Item, ...], tuple[Item, ...]]:
    joints = params.get("wheel_joints") or {}
    order = tuple(kind.positions) if kind else drives.UNDRIVEN_POSITIONS
    items = tuple(Item(k, yaml_value(joints[k]), f"wheel_joints.{k}") for k in order
                  if k in joints)
    geometry: list[Item] = []
    if kind is None:
        return items, ()
    radius = _num(params, "wheel_rad")
    if radius:
        geometry.append(Item("radius", radius, "wheel_rad"))
    for key, seeds in kind.seeds:
        values = [v for v in (_num(params, s) for s in seeds) if v]
        if len(values) < len(seeds):
            continue
        value = values[0] if len(values) == 1 else \
            "{" + ", ".join(f"{a}: {v}" for a, v in zip("xy", values, strict=False)) + "}"
        geometry.append(Item(key, value, ", ".join(seeds)))
    return items, tuple(geometry)


def _number(value: Any) -> float | None:
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) \
        else None


def _flow(values: dict[str, float]) -> str:
    return "{" + ", ".join(f"{k}: {yaml_value(v)}" for k, v in values.items()) + "}"


def _seed_homing(params: Mapping[str, Any], joints: list[str],
                 notes: list[str]) -> tuple[str, tuple[Item, ...]] | None:
    """The seed's homing_phases / homing_config as a posture named homing (one phase: the
    target qf; two: a waypoint qm, then qf; every joint, 0.0 where the seed defaults it)."""
    phases = [p for p in (_number(x) for x in params.get("homing_phases") or []) if p]
    if not phases or not joints:
        return None
    config = params.get("homing_config") or {}

    def targets(key: str) -> dict[str, float]:
        return {j: _number((config.get(j) or {}).get(key)) or 0.0 for j in joints}

    if any("qi" in (config.get(j) or {}) for j in joints):
        notes.append("homing_config.<joint>.qi not imported: the homing starts from the "
                     "measured position")
    keys: list[Item] = []
    if len(phases) == 2:
        keys.append(Item("waypoints", f"[{{duration: {yaml_value(phases[0])}, joints: "
                     f"{_flow(targets('qm'))}}}]", "homing_phases[0], homing_config.<joint>.qm"))
    keys += [Item("duration", yaml_value(phases[-1]), f"homing_phases[{len(phases) - 1}]"),
             Item("joints", _flow(targets("qf")), "homing_config.<joint>.qf"),
             Item("lock_wheels", "true", "the seed locks the wheels while homing")]
    return "homing", tuple(keys)


def _transitions(params: Mapping[str, Any], joints: list[str],
                 notes: list[str]) -> list[tuple[str, tuple[Item, ...]]]:
    """rest_duration / stand_duration with joint_targets.<joint>.q_rest / q_stand."""
    targets = params.get("joint_targets") or {}
    out: list[tuple[str, tuple[Item, ...]]] = []
    for name, end_kp in TRANSITIONS.items():
        duration = _number(params.get(f"{name}_duration"))
        if duration is None or not joints:
            continue
        if duration <= 0:
            notes.append(f"{name}_duration {duration:g}: no {name} posture (omni_controller "
                         "has none either, or commands NaN for a cycle)")
            continue
        values = {j: _number((targets.get(j) or {}).get(f"q_{name}")) or 0.0 for j in joints}
        out.append((name, (Item("duration", yaml_value(duration), f"{name}_duration"),
                           Item("joints", _flow(values), f"joint_targets.<joint>.q_{name}"),
                           Item("end_kp_scale", end_kp))))
    return out


def _postures(params: Mapping[str, Any], notes: list[str]) \
        -> tuple[tuple[str, tuple[Item, ...]], ...]:
    joints = [j for j in params.get("joints") or [] if isinstance(j, str)]
    found = _transitions(params, joints, notes)
    homing = _seed_homing(params, joints, notes)
    return tuple(found + ([homing] if homing else []))


def _safety(params: Mapping[str, Any]) -> tuple[tuple[Item, ...], tuple[Item, ...]]:
    """(safety items, command items) from safety.*: the two reference timeouts are the
    description's command.*_reference_timeout."""
    safety = params.get("safety") if isinstance(params.get("safety"), dict) else {}
    assert isinstance(safety, dict)
    items = [Item(k, yaml_value(safety[k]), f"safety.{k}") for k in SAFETY if k in safety]
    default = safety.get("default_config") or {}
    config = {j: _number((v or {}).get("q")) for j, v in default.items() if isinstance(v, dict)}
    if config:
        items.append(Item("default_config", _flow({j: q for j, q in config.items()
                                                    if q is not None}),
                          "safety.default_config.<joint>.q"))
    command = [Item(f"{k}_reference_timeout", yaml_value(float(safety[f"{k}_reference_timeout"])),
                    f"safety.{k}_reference_timeout") for k in ("joints", "wheels")
               if _number(safety.get(f"{k}_reference_timeout"))]
    return tuple(items), tuple(command)


def _known(key: str, value: Any) -> list[str]:
    """Dotted names of the parameters below `key` this module does not map."""
    if key == "safety" and isinstance(value, dict):
        mapped = {*SAFETY, "default_config", "joints_reference_timeout",
                  "wheels_reference_timeout"}
        return [n for k, v in value.items() if k not in mapped for n in _flatten(v, f"safety.{k}")]
    if key == "odometry" and isinstance(value, dict):
        return [n for k, v in value.items() if k not in ("source", "wheel_rate_noise")
                for n in _flatten(v, f"odometry.{k}")]
    if key == "motion_limits" and isinstance(value, dict):
        return [n for n in _flatten(value, "motion_limits")
                if n.split(".")[-1] not in migrate_r2c.LIMITS or n.count(".") != 2]
    if key == "velocity_lpf" and isinstance(value, dict):
        return [n for k, v in value.items() if k not in ("enabled", "cutoff_freq")
                for n in _flatten(v, f"velocity_lpf.{k}")]
    return []


def _filter(params: Mapping[str, Any]) -> tuple[Item, ...]:
    lpf = params.get("velocity_lpf") if isinstance(params.get("velocity_lpf"), dict) else {}
    assert isinstance(lpf, dict)
    values = [f"enabled: {yaml_value(bool(lpf['enabled']))}" if "enabled" in lpf else "",
              f"cutoff_frequency: {yaml_value(float(lpf['cutoff_freq']))}"
              if _number(lpf.get("cutoff_freq")) else ""]
    shown = ", ".join(v for v in values if v)
    return (Item("twist_filter", "{" + shown + "}", "velocity_lpf.enabled, velocity_lpf."
                 "cutoff_freq"),) if shown else ()


def _saturation(params: Mapping[str, Any]) -> tuple[Item, ...]:
    """wheel_saturation, wheel_saturation_margin and motion_limits.<axis>.max_* (the names of
    the generated controller)."""
    out = []
    if isinstance(params.get("wheel_saturation"), str):
        out.append(Item("saturation", yaml_value(params["wheel_saturation"]), "wheel_saturation"))
    margin = _number(params.get("wheel_saturation_margin"))
    if margin is not None:
        out.append(Item("saturation_margin", yaml_value(margin), "wheel_saturation_margin"))
    raw = params.get("motion_limits")
    limits: dict[str, Any] = raw if isinstance(raw, dict) else {}
    axes = {a: {q: v for key, q in migrate_r2c.LIMITS.items()
                if (v := _number((limits.get(a) or {}).get(key)))}
            for a in "xyz" if isinstance(limits.get(a), dict)}
    axes = {a: bounds for a, bounds in axes.items() if bounds}
    if axes:
        text = "{" + ", ".join(f"{a}: {_flow(b)}" for a, b in axes.items()) + "}"
        out.append(Item("motion_limits", text, "motion_limits.<axis>.max_acceleration, "
                        "max_deceleration, max_jerk"))
    return tuple(out)


def _twist_limits(params: Mapping[str, Any], kind: drives.Drive | None) -> tuple[Item, ...]:
    """twist_max_x/y/z (today's names), else twist_limits.x/y/z (earlier generated ones)."""
    raw = params.get("twist_limits")
    nested: dict[str, Any] = raw if isinstance(raw, dict) else {}
    out = []
    for axis in kind.axes if kind else "xz":
        flat = _number(params.get(f"twist_max_{axis}"))
        if flat is not None:
            out.append(Item(axis, yaml_value(abs(flat)), f"twist_max_{axis}"))
        elif _number(nested.get(axis)) is not None:
            out.append(Item(axis, yaml_value(float(nested[axis])), f"twist_limits.{axis}"))
    return tuple(out) if kind else ()


def import_params(doc: SourceDoc, controller: str, name: str, urdf: Path,
                  packages: Mapping[str, Path], target: Path) -> Imported:
    params = _section(doc, controller)
    r2c = migrate_r2c.controller_kind(params)
    if r2c is not None:
        view, missing, r2c_notes = migrate_r2c.import_r2c(
            r2c, params, doc.file.name, controller, name, urdf, packages, target,
            _update_rate(doc))
        return Imported(view, missing, r2c_notes)
    drive = str(params.get("feet_type", drives.NONE))
    unknown = tuple(n for key, value in params.items() if key not in KNOWN
                    for n in _flatten(value, key)) + tuple(
        n for key, value in params.items() for n in _known(key, value))
    notes: list[str] = []
    kind = drives.drive(drive)
    if kind is None:
        dropped = [k for k in ("wheel_rad", *drives.SEEDS) if k in params]
        if dropped:
            notes.append(f"{', '.join(dropped)} dropped: feet_type {drive} has no wheel IK")
    wheel_items, geometry = _wheels(params, kind)
    twist = _twist_limits(params, kind)
    if kind:
        mode = params.get("wheel_mode")
        if isinstance(mode, str):  # omni_controller takes anything but "direct" as ik
            geometry += (Item("mode", yaml_value("direct" if mode == "direct" else "ik"),
                              "wheel_mode"),)
        geometry += _filter(params)
    geometry += _saturation(params)
    safety, timeouts = _safety(params)
    sim = bool(params.get("sim", False))
    gains = [f"{k}: {_num(params, 'sim_' + k)}" for k in ("kp", "kd") if _num(params, "sim_" + k)]
    postures = _postures(params, notes)
    rate = _update_rate(doc)
    view = DescriptionView(
        modeline=modeline_for(target),
        header=(f"Imported by `mulinex-gen import-params` from {doc.file.name} "
                f"(controller {controller}); each value names the parameter it came from.",),
        name=name,
        description=f"{name} (imported from {doc.file.name})",
        urdf_file=relative(urdf, target),
        urdf_args=(),
        urdf_packages=tuple(Item(k, yaml_value(relative(v, target)))
                            for k, v in sorted(packages.items())),
        base_link=Item("base_link", '"base_link"'),
        ros=(Item("controller_name", yaml_value(controller)),
             *((Item("update_rate", str(rate), "controller_manager update_rate"),) if rate
               else ())),
        hardware=(*fresh_description_items(sim),
                  *((Item("sim_gains", "{" + ", ".join(gains) + "}", "sim_kp, sim_kd"),)
                    if gains else ())),
        drive=Item("drive", yaml_value(drive), "feet_type"),
        wheel_joints=wheel_items,
        wheel_params=geometry,
        twist_limits=twist,
        joints=tuple(Item("", yaml_value(j)) for j in params.get("joints") or []),
        second_encoder_joints=tuple(Item("", yaml_value(j))
                                    for j in params.get("second_encoder_joints") or []),
        distributors=tuple(Item("", yaml_value(d)) for d in params.get("distributor_names") or []),
        postures=postures,
        command=_items(params, [("input_frequency", "input_frequency", "input_frequency"),
                                ("BestEffort_QOS", "best_effort_qos", "BestEffort_QOS"),
                                ("deadline_misses_to_inactive", "deadline_misses_to_inactive",
                                 "deadline_misses_to_inactive"),
                                ("deadline_qos", "deadline_qos", "deadline_qos")])
        + _stream_loss(params) + timeouts + (CHAINABLE,),
        safety=safety,
        publish=_publish(params),
        odometry=_odometry(params),
        notes=tuple(f"not imported (no description key): {n}" for n in unknown) + tuple(notes),
    )
    return Imported(view, unknown, tuple(notes))
