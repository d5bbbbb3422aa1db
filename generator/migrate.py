"""`mulinex-gen import-params`: a description from an existing omni_controller parameter file.

The hand-written Mulinex controller is configured by a ROS parameter file
(`omni_controller: ros__parameters: {wheel_joints: ..., feet_type: ..., homing_config: ...}`).
Every seed parameter maps to a description key; parameters this tool does not know are
reported, never silently dropped.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from generator.description_view import DescriptionView, Item, modeline_for, relative, yaml_value
from generator.hardware_import import fresh_description_items
from generator.load import SourceDoc

# Seed parameters handled by _view (the README's parameter table and the generated ones).
KNOWN = frozenset({
    "wheel_joints", "joints", "distributor_names", "second_encoder_joints", "feet_type",
    "wheel_rad", "driveshaft_x", "driveshaft_y", "mecanum_angle", "track_width",
    "input_frequency", "BestEffort_QOS", "sim", "pub_odom", "pub_performance", "homing_phases",
    "homing_config", "twist_limits", "deadline_misses_to_inactive", "deadline_qos", "sim_kp",
    "sim_kd",
})
IK_DRIVES = ("mecanum", "differential")


class ImportError_(Exception):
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
    raise ImportError_(f"no `{controller}: ros__parameters:` section (top-level keys: {keys}); "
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


def _wheels(params: Mapping[str, Any], drive: str) -> tuple[tuple[Item, ...], tuple[Item, ...]]:
    joints = params.get("wheel_joints") or {}
    order = ("LF", "LH", "RF", "RH") if drive == "mecanum" else ("LEFT", "RIGHT")
    items = tuple(Item(k, yaml_value(joints[k]), f"wheel_joints.{k}") for k in order
                  if k in joints)
    geometry: list[Item] = []
    if drive in IK_DRIVES:
        radius = _num(params, "wheel_rad")
        if radius:
            geometry.append(Item("radius", radius, "wheel_rad"))
    if drive == "mecanum":
        x, y = _num(params, "driveshaft_x"), _num(params, "driveshaft_y")
        if x and y:
            geometry.append(Item("driveshaft", f"{{x: {x}, y: {y}}}", "driveshaft_x, driveshaft_y"))
        angle = _num(params, "mecanum_angle")
        if angle:
            geometry.append(Item("mecanum_angle", angle, "mecanum_angle"))
    if drive == "differential":
        track = _num(params, "track_width")
        if track:
            geometry.append(Item("track_width", track, "track_width"))
    return items, tuple(geometry)


def _homing(params: Mapping[str, Any]) -> tuple[str, tuple[Item, ...]]:
    phases = params.get("homing_phases") or []
    config = params.get("homing_config") or {}
    joints = list(params.get("joints") or [])
    entries = []
    for joint in [j for j in joints if j in config] + [j for j in config if j not in joints]:
        cfg = config[joint] if isinstance(config[joint], dict) else {}
        keys = ("qi", "qm", "qf") if len(phases) == 2 else ("qi", "qf")
        values = ", ".join(f"{k}: {yaml_value(float(cfg[k]))}" for k in keys
                           if isinstance(cfg.get(k), int | float)
                           and not isinstance(cfg.get(k), bool))
        entries.append(Item(joint, f"{{{values}}}", f"homing_config.{joint}"))
    phase_list = "[" + ", ".join(yaml_value(float(p)) for p in phases
                                 if isinstance(p, int | float)) + "]  # homing_phases"
    return phase_list, tuple(entries)


def import_params(doc: SourceDoc, controller: str, name: str, urdf: Path,
                  packages: Mapping[str, Path], target: Path) -> Imported:
    params = _section(doc, controller)
    drive = str(params.get("feet_type", "none"))
    unknown = tuple(n for key, value in params.items() if key not in KNOWN
                    for n in _flatten(value, key))
    notes = []
    if drive not in IK_DRIVES:
        dropped = [k for k in ("wheel_rad", "driveshaft_x", "driveshaft_y", "mecanum_angle",
                               "track_width") if k in params]
        if dropped:
            notes.append(f"{', '.join(dropped)} dropped: feet_type {drive} has no wheel IK")
    wheel_items, geometry = _wheels(params, drive)
    raw_limits = params.get("twist_limits")
    limits: dict[str, Any] = raw_limits if isinstance(raw_limits, dict) else {}
    axes = "xyz" if drive == "mecanum" else "xz"
    twist = tuple(Item(a, yaml_value(float(limits[a])), f"twist_limits.{a}") for a in axes
                  if isinstance(limits.get(a), int | float)) if drive in IK_DRIVES else ()
    sim = bool(params.get("sim", False))
    gains = [f"{k}: {_num(params, 'sim_' + k)}" for k in ("kp", "kd") if _num(params, "sim_" + k)]
    phases, homing = _homing(params)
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
        homing_phases=phases,
        homing_joints=homing,
        command=_items(params, [("input_frequency", "input_frequency", "input_frequency"),
                                ("BestEffort_QOS", "best_effort_qos", "BestEffort_QOS"),
                                ("deadline_misses_to_inactive", "deadline_misses_to_inactive",
                                 "deadline_misses_to_inactive"),
                                ("deadline_qos", "deadline_qos", "deadline_qos")]),
        publish=_items(params, [("pub_odom", "odometry", "pub_odom"),
                                ("pub_performance", "performance", "pub_performance")]),
        notes=tuple(f"not imported (no description key): {n}" for n in unknown) + tuple(notes),
    )
    return Imported(view, unknown, tuple(notes))
