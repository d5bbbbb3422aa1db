"""`mulinex-gen import-params` for ros2_controllers' drive controllers: a description from a
diff_drive_controller or mecanum_drive_controller parameter file.

The names are those of their generate_parameter_library definitions (diff_drive_controller's
`diff_drive_controller_parameter.yaml`, mecanum_drive_controller's
`mecanum_drive_controller.yaml`, and the speed limiter's `linear.x.*` / `angular.z.*` of
control_toolbox): wheel joint names, wheel radius and separation, `cmd_vel_timeout` /
`reference_timeout`, the per-axis velocity, acceleration, deceleration and jerk limits,
`base_frame_id`. Every mapped name gets one note saying where it went; every name without a
counterpart is reported by name with why (the covariance diagonals: ours follow from the
kinematics). The odometry settings go to the odometry section (`publish.odometry: pose`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from generator.integrate.description_view import (
    DescriptionView,
    Item,
    modeline_for,
    relative,
    yaml_value,
)
from generator.integrate.hardware_import import fresh_description_items
from generator.model import drives
from generator.model.motion_limits import QUANTITIES

DIFF_DRIVE = "diff_drive_controller"
MECANUM = "mecanum_drive_controller"
# The description's wheel positions of the mecanum controller's four wheel parameters.
MECANUM_WHEELS = (("front_left", "LF"), ("rear_left", "LH"), ("front_right", "RF"),
                  ("rear_right", "RH"))
# The speed limiter's axes: (parameter prefix, description axis).
AXES = (("linear.x", "x"), ("linear.y", "y"), ("angular.z", "z"))
# speed limiter name -> motion_limits quantity (the description's keys, QUANTITIES)
LIMITS = dict(zip(("max_acceleration", "max_deceleration", "max_jerk"), QUANTITIES,
                  strict=True))
# Names whose negative / reverse twin must equal the forward bound (the description's bounds
# are symmetric): twin -> the bound it mirrors.
MIRRORS = {"min_velocity": "max_velocity", "min_acceleration": "max_acceleration",
           "min_jerk": "max_jerk", "max_acceleration_reverse": "max_acceleration",
           "max_deceleration_reverse": "max_deceleration"}
SWITCHES = {"has_velocity_limits": ("max_velocity",),
            "has_acceleration_limits": ("max_acceleration", "max_deceleration"),
            "has_jerk_limits": ("max_jerk",)}
# Names with no description key, and why (the covariances follow from the kinematics).
NO_COUNTERPART = {
    "pose_covariance_diagonal": "the pose covariance is propagated from the kinematics and "
                                "odometry.wheel_rate_noise",
    "twist_covariance_diagonal": "the twist covariance is F diag(noise^2) F^T from the "
                                 "kinematics and odometry.wheel_rate_noise",
    "velocity_rolling_window_size": "the twist is not averaged: each period's FK twist is "
                                    "integrated exactly",
}


def flatten(params: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested and dotted parameter names alike, as dotted names."""
    out: dict[str, Any] = {}
    for key, value in params.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            out.update(flatten(value, f"{name}."))
        else:
            out[name] = value
    return out


def controller_kind(params: Mapping[str, Any]) -> str | None:
    """DIFF_DRIVE, MECANUM or None (not one of ros2_controllers' drive controllers)."""
    flat = flatten(params)
    if "left_wheel_names" in flat or "right_wheel_names" in flat:
        return DIFF_DRIVE
    if any(n.startswith(("front_left_wheel_", "rear_right_wheel_")) for n in flat) \
            or "kinematics.wheels_radius" in flat:
        return MECANUM
    return None


def _number(value: Any) -> float | None:
    """A finite number; None for anything else (NaN is the speed limiter's "not limited")."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value) if math.isfinite(value) else None


@dataclass
class _Import:
    flat: dict[str, Any]
    notes: list[str]
    unknown: list[str]
    used: set[str]

    def mapped(self, name: str, where: str) -> None:
        self.used.add(name)
        self.notes.append(f"{name} -> {where}")

    def missing(self, name: str, why: str) -> None:
        self.used.add(name)
        self.unknown.append(name)
        self.notes.append(f"not imported ({why}): {name}")


def _odometry(imp: _Import) -> tuple[Item, ...]:
    """The odometry section: frames, transform, rate and source (open_loop, else
    position_feedback: wheel positions or velocities; ros2_controllers' default is positions)."""
    items: list[Item] = []
    # the names the odometry section shares with ros2_controllers, each with the values it takes
    same: dict[str, Callable[[Any], bool]] = {
        "odom_frame_id": lambda v: isinstance(v, str),
        "enable_odom_tf": lambda v: isinstance(v, bool),
        "publish_rate": lambda v: _number(v) is not None}
    for name, accepts in same.items():
        value = imp.flat.get(name)
        if accepts(value):
            imp.mapped(name, f"odometry.{name}")
            items.append(Item(name, yaml_value(value), name))
    open_loop, feedback = imp.flat.get("open_loop"), imp.flat.get("position_feedback")
    if open_loop is True or isinstance(feedback, bool):
        source = "open_loop" if open_loop is True else "position" if feedback else "velocity"
        seed = "open_loop" if open_loop is True else "position_feedback"
        for name in ("open_loop", "position_feedback"):
            if name in imp.flat:
                imp.mapped(name, f"odometry.source: {source}")
        items.append(Item("source", yaml_value(source), seed))
    elif open_loop is False:
        imp.mapped("open_loop", "odometry.source (false: from the wheels, the default)")
    enable, prefix = imp.flat.get("tf_frame_prefix_enable"), imp.flat.get("tf_frame_prefix")
    if isinstance(enable, bool):
        # ros2_controllers: the prefix, or the node's namespace when it is empty ("~" here)
        value = (prefix or "~") if enable and isinstance(prefix, str | type(None)) else ""
        imp.mapped("tf_frame_prefix_enable", f"odometry.tf_frame_prefix: {value!r}")
        if "tf_frame_prefix" in imp.flat:
            imp.mapped("tf_frame_prefix", f"odometry.tf_frame_prefix: {value!r}")
        items.append(Item("tf_frame_prefix", yaml_value(value),
                          "tf_frame_prefix_enable, tf_frame_prefix"))
    return tuple(items)


def _limits(imp: _Import, axes: str) -> tuple[tuple[Item, ...], Item | None]:
    """The twist limits and the motion limits from linear.x.* / linear.y.* / angular.z.*."""
    twist: list[Item] = []
    motion: dict[str, dict[str, float]] = {}
    names: list[str] = []
    for prefix, axis in AXES:
        group = {n.removeprefix(prefix + "."): v for n, v in imp.flat.items()
                 if n.startswith(prefix + ".")}
        if not group:
            continue
        if axis not in axes:
            for key in group:
                imp.missing(f"{prefix}.{key}", f"this drive has no axis {axis}")
            continue
        off = {bound for switch, bounds in SWITCHES.items() if group.get(switch) is False
               for bound in bounds}
        for switch, bounds in SWITCHES.items():
            if switch in group:
                named = ", ".join(f"{prefix}.{b}" for b in bounds)
                imp.mapped(f"{prefix}.{switch}", f"decides whether {named} "
                           f"{'is' if len(bounds) == 1 else 'are'} imported")
        for key, value in group.items():
            name = f"{prefix}.{key}"
            if key in SWITCHES:
                continue
            number = _number(value)
            bound = MIRRORS.get(key, key)
            if bound in off:
                imp.missing(name, f"has_* is false: {prefix}.{bound} does not limit")
            elif key in MIRRORS:
                forward = _number(group.get(bound))
                if number is None or (forward is not None and abs(number) == forward):
                    imp.mapped(name, f"the same bound as {prefix}.{bound} (the description's "
                               "bounds are symmetric)")
                elif forward is None:
                    imp.missing(name, f"without {prefix}.{bound}: the description's bounds "
                                "are symmetric")
                else:
                    imp.missing(name, f"differs from {prefix}.{bound}: the description's "
                                "bounds are symmetric")
            elif number is None:
                imp.mapped(name, "not limited (NaN or unset), as the description's default")
            elif key == "max_velocity":
                twist.append(Item(axis, yaml_value(abs(number)), name))
                imp.mapped(name, f"wheels.twist_limits.{axis}")
            elif key in LIMITS:
                motion.setdefault(axis, {})[LIMITS[key]] = abs(number)
                names.append(name)
                imp.mapped(name, f"wheels.motion_limits.{axis}.{LIMITS[key]}")
            else:
                imp.missing(name, "no description key")
    if not motion:
        return tuple(twist), None
    text = "{" + ", ".join(
        f"{axis}: {{" + ", ".join(f"{q}: {yaml_value(v)}" for q, v in bounds.items()) + "}"
        for axis, bounds in motion.items()) + "}"
    return tuple(twist), Item("motion_limits", text, ", ".join(names))


def _wheels(imp: _Import, kind: str) -> tuple[tuple[Item, ...], list[Item]]:
    """The wheel joints and the geometry the description can take."""
    flat, joints, geometry = imp.flat, [], []
    if kind == DIFF_DRIVE:
        for side, position in (("left", "LEFT"), ("right", "RIGHT")):
            names = flat.get(f"{side}_wheel_names") or []
            if names:
                joints.append(Item(position, yaml_value([str(n) for n in names]),
                                   f"{side}_wheel_names"))
                imp.mapped(f"{side}_wheel_names", f"wheels.joints.{position}")
        radius = _number(flat.get("wheel_radius"))
        scales = {s: _number(flat.get(f"{s}_wheel_radius_multiplier")) for s in ("left", "right")}
        if radius:
            same = scales["left"] == scales["right"]
            factor = (scales["left"] or 1.0) if same else 1.0
            geometry.append(Item("radius", yaml_value(radius * factor), "wheel_radius"))
            imp.mapped("wheel_radius", "wheels.radius")
            for side in scales:
                name = f"{side}_wheel_radius_multiplier"
                if name not in flat:
                    continue
                if same:
                    imp.mapped(name, "wheels.radius (multiplied)")
                else:
                    imp.missing(name, "one radius for every wheel")
        separation = _number(flat.get("wheel_separation"))
        if separation:
            factor = _number(flat.get("wheel_separation_multiplier")) or 1.0
            geometry.append(Item("track_width", yaml_value(separation * factor),
                                 "wheel_separation"))
            imp.mapped("wheel_separation", "wheels.track_width")
            if "wheel_separation_multiplier" in flat:
                imp.mapped("wheel_separation_multiplier", "wheels.track_width (multiplied)")
        if "wheels_per_side" in flat:
            imp.mapped("wheels_per_side", "implied by the LEFT and RIGHT lists")
        timeout = _number(flat.get("cmd_vel_timeout"))
        if timeout:
            imp.mapped("cmd_vel_timeout", "command.wheels_reference_timeout")
        return tuple(joints), geometry
    for stem, position in MECANUM_WHEELS:
        for name in (f"{stem}_wheel_command_joint_name", f"{stem}_wheel_name"):
            if flat.get(name):
                joints.append(Item(position, yaml_value(str(flat[name])), name))
                imp.mapped(name, f"wheels.joints.{position}")
                break
        state = f"{stem}_wheel_state_joint_name"
        if state in flat:
            command = flat.get(f"{stem}_wheel_command_joint_name")
            if not flat[state] or flat[state] == command:
                imp.mapped(state, "the command joint's state (the same joint)")
            else:
                imp.missing(state, "state and command joints are one joint")
    radius = _number(flat.get("kinematics.wheels_radius"))
    if radius:
        geometry.append(Item("radius", yaml_value(radius), "kinematics.wheels_radius"))
        imp.mapped("kinematics.wheels_radius", "wheels.radius")
    for name in ("kinematics.sum_of_robot_center_projection_on_X_Y_axis", "kinematics.wheels_k"):
        if name in flat:
            imp.missing(name, "lx + ly: wheels.driveshaft x and y are derived from the URDF")
    for axis in ("x", "y", "theta"):
        name = f"kinematics.base_frame_offset.{axis}"
        if name in flat:
            if _number(flat[name]) == 0.0:
                imp.mapped(name, "0: the base frame is urdf.base_link itself")
            else:
                imp.missing(name, "the IK is about urdf.base_link")
    timeout = _number(flat.get("reference_timeout"))
    if timeout:
        imp.mapped("reference_timeout", "command.wheels_reference_timeout")
    elif "reference_timeout" in flat:
        imp.missing("reference_timeout", "0 resets the reference every cycle; the description "
                    "needs a timeout > 0")
    return tuple(joints), geometry


def import_r2c(kind: str, params: Mapping[str, Any], doc_name: str, controller: str,
               name: str, urdf: Path, packages: Mapping[str, Path], target: Path,
               update_rate: int | None) -> tuple[DescriptionView, tuple[str, ...], tuple[str, ...]]:
    """(the description, the names without a counterpart, the notes) of a ros2_controllers
    drive controller's parameters."""
    imp = _Import(flatten(params), [], [], set())
    drive = (drives.Differential if kind == DIFF_DRIVE else drives.Mecanum).name
    joints, geometry = _wheels(imp, kind)
    twist, motion = _limits(imp, drives.DRIVES[drive].axes)
    if motion:
        geometry.append(motion)
    if "type" in imp.flat:
        imp.mapped("type", "the generated controller's own plugin type")
    base = imp.flat.get("base_frame_id")
    if isinstance(base, str) and base:
        imp.mapped("base_frame_id", "urdf.base_link")
    timeout = _number(imp.flat.get("cmd_vel_timeout" if kind == DIFF_DRIVE
                                   else "reference_timeout"))
    odometry = _odometry(imp)
    stamped: tuple[Item, ...] = ()
    if isinstance(imp.flat.get("use_stamped_vel"), bool):  # Humble's diff_drive_controller
        imp.mapped("use_stamped_vel", "command.twist_stamped")
        stamped = (Item("twist_stamped", yaml_value(imp.flat["use_stamped_vel"]),
                        "use_stamped_vel"),)
    for key in imp.flat:
        if key in imp.used:
            continue
        imp.missing(key, NO_COUNTERPART.get(key, "no description key"))
    view = DescriptionView(
        modeline=modeline_for(target),
        header=(f"Imported by `mulinex-gen import-params` from {doc_name} ("
                f"{kind if controller == kind else f'{kind} {controller}'}); each value names "
                "the parameter it came from.",),
        name=name,
        description=f"{name} (imported from {doc_name}, {kind})",
        urdf_file=relative(urdf, target),
        urdf_args=(),
        urdf_packages=tuple(Item(k, yaml_value(relative(v, target)))
                            for k, v in sorted(packages.items())),
        base_link=Item("base_link", yaml_value(base if isinstance(base, str) and base
                                               else "base_link"),
                       "base_frame_id" if isinstance(base, str) and base else ""),
        ros=(Item("controller_name", yaml_value(controller)),
             *((Item("update_rate", str(update_rate), "controller_manager update_rate"),)
               if update_rate else ())),
        hardware=fresh_description_items(False),
        drive=Item("drive", yaml_value(drive), kind),
        wheel_joints=joints,
        wheel_params=tuple(geometry),
        twist_limits=twist,
        joints=(),
        second_encoder_joints=(),
        distributors=(),
        postures=(),
        command=(*((Item("wheels_reference_timeout", yaml_value(timeout),
                         "cmd_vel_timeout" if kind == DIFF_DRIVE else "reference_timeout"),)
                   if timeout else ()), *stamped),
        safety=(Item("enabled", "false", f"{kind} has no safety supervisor"),),
        publish=(Item("odometry", '"pose"', f"{kind} publishes nav_msgs/Odometry"),),
        odometry=odometry,
        notes=tuple(imp.notes),
    )
    return view, tuple(imp.unknown), tuple(imp.notes)
