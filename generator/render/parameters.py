"""The controller's ROS parameters, one row each: name, type, this robot's default, meaning,
validation, and where the core takes it. Part of the view stage. Every place that lists the
parameters renders these rows — the generate_parameter_library definition with its validators,
core::Params (members, defaults) with each parameter's checks and messages, the adapter's copy
into it, the ready controllers.yaml and the README table — so they cannot drift. Adding a
parameter is one row.

Names and meanings follow today's hand-written omni_controller (twist_max_*, wheel_mode,
velocity_lpf.*, rest_duration, joint_targets.<joint>.q_rest, safety.*, ...).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass, field

from generator.base.literals import yaml_double
from generator.kinematics.drives import Parameters
from generator.model import drives, endpoints, wheel_saturation
from generator.model.features import features
from generator.model.motion_limits import UNITS
from generator.model.robot import Robot, Wheels
from generator.render.posture_view import PostureView, SafetyView, limits_literals

STRUCTURAL = "structural"  # read_only: on_configure fails when it differs from the generated one
CONFIGURE = "configure"  # read when the controller is configured (QoS, subscriptions)
RUNTIME = "runtime"  # tunable while running (handed over as a whole Config)


@dataclass(frozen=True)
class Rule:
    """One validator of a parameter, as generate_parameter_library names it and as the core
    checks it: `cpp` holds for a valid value `{x}` ("": the core's type already ensures it),
    `text` completes "<name> must be ..."."""

    cpp: str
    text: str
    gpl: tuple[str, str] | None = None  # (validator, YAML arguments); None: the core's only

    def check(self, x: str) -> str:
        return self.cpp.replace("{x}", x)


def _cpp_number(literal: str, cpp_type: str) -> str:
    """A YAML number literal as a C++ literal of `cpp_type`."""
    if cpp_type == "double":
        return literal if any(c in literal for c in ".en") else literal + ".0"
    return literal + ("U" if cpp_type.startswith("std::uint") else "")


def gt(value: str, cpp_type: str = "double") -> Rule:
    finite = "std::isfinite({x}) && " if cpp_type == "double" else ""
    return Rule(f"{finite}{{x}} > {_cpp_number(value, cpp_type)}",
                f"{'a finite number' if finite else 'an integer'} > {value}",
                ("gt<>", f"[{value}]"))


def gt_eq(value: str, cpp_type: str = "double") -> Rule:
    finite = "std::isfinite({x}) && " if cpp_type == "double" else ""
    return Rule(f"{finite}{{x}} >= {_cpp_number(value, cpp_type)}",
                f"{'a finite number' if finite else 'an integer'} >= {value}",
                ("gt_eq<>", f"[{value}]"))


def bounds(lower: str, upper: str) -> Rule:
    return Rule(f"{{x}} >= {_cpp_number(lower, 'double')} && {{x}} <= "
                f"{_cpp_number(upper, 'double')}", f"within [{lower}, {upper}]",
                ("bounds<>", f"[{lower}, {upper}]"))


def one_of(values: tuple[str, ...]) -> Rule:
    """A string among `values`; the core holds it as an enumerator or a flag (always valid)."""
    return Rule("", f"one of {', '.join(values)}", ("one_of<>", f"[{_strings(values)}]"))


FINITE = Rule("std::isfinite({x})", "a finite number")
UNIQUE = Rule("", "unique", ("unique<>", "null"))


def within_joint_limits(index: int, lower: str, upper: str) -> Rule:
    """Within the URDF limits of joint `index` (bounds<> for ROS when the URDF bounds it; the
    core's check also refuses NaN where the URDF sets no limits)."""
    return Rule(f"{{x}} >= kLowerLimit[{index}] && {{x}} <= kUpperLimit[{index}]",
                "within the URDF limits of its joint",
                ("bounds<>", f"[{lower}, {upper}]") if lower and upper else None)


# Rollers (almost) along the rolling direction make vy unobservable: |cot(angle)| >= MIN_COT.
ROLLER_ANGLE = Rule(f"std::abs(std::tan({{x}} * 0.017453292519943295)) <= "
                    f"{1.0 / drives.Mecanum.MIN_COT!r}",
                    "away from 90 (|tan| <= 10: rollers along the rolling direction lose the "
                    "lateral axis)")


@dataclass(frozen=True)
class Choice:
    """One value of a string parameter the core holds as an enumerator."""

    value: str
    enumerator: str


@dataclass(frozen=True)
class RosParameter:
    name: str  # dotted ROS name
    type: str  # generate_parameter_library type
    default: str  # YAML literal (this robot's value)
    description: str
    when: str = RUNTIME
    rules: tuple[Rule, ...] = ()
    core: str = ""  # the core::Params member it sets ("" = the adapter's own)
    core_expr: str = "{v}"  # C++ expression of the value, {v} = the parameter
    note: str = ""  # comment in the generated controllers.yaml
    cpp_type: str = ""  # the core member's type ("" = the GPL type's)
    unit: str = ""
    checked: bool = True  # the core checks its rules (False: the core does not use it)
    choices: tuple[Choice, ...] = ()  # string parameters the core holds as an enum
    enum: str = ""  # that enum's C++ name
    cpp_default: str = ""  # the core member's initializer ("" = from the default)

    @property
    def read_only(self) -> bool:
        return self.when == STRUCTURAL

    @property
    def member(self) -> str:
        """The C++ member path in generate_parameter_library's Params struct."""
        return self.name

    @property
    def empty_list(self) -> bool:
        return self.default == "[]"

    @property
    def validation(self) -> tuple[tuple[str, str], ...]:
        """generate_parameter_library's validators (name, YAML arguments)."""
        return tuple(r.gpl for r in self.rules if r.gpl is not None)

    @property
    def core_type(self) -> str:
        if self.cpp_type or self.enum:
            return self.cpp_type or self.enum
        return {"double": "double", "bool": "bool", "int": "std::int64_t"}[self.type]

    @property
    def core_default(self) -> str:
        """This robot's value as the core member's C++ initializer."""
        if self.enum:
            value = json.loads(self.default)
            return f"{self.enum}::" + next(c.enumerator for c in self.choices
                                           if c.value == value)
        if self.cpp_default:
            return self.cpp_default
        return _cpp_number(self.default, self.core_type) if self.type in ("double", "int") \
            else self.default

    def to_core(self) -> str:
        """The C++ expression of the value, reading from `params`."""
        if self.enum:
            return _enum_expr(self, f"params.{self.member}")
        return self.core_expr.replace("{v}", f"params.{self.member}")


def _enum_expr(p: RosParameter, v: str) -> str:
    """The enumerator of the string `v`: a chain of comparisons, the first choice last."""
    first, *rest = p.choices
    expr = f"core::{p.enum}::{first.enumerator}"
    for i, c in enumerate(reversed(rest)):
        otherwise = f"({expr})" if i else expr
        expr = f'{v} == "{c.value}" ? core::{p.enum}::{c.enumerator} : {otherwise}'
    return expr


@dataclass(frozen=True)
class Node:
    """One key of the nested YAML of the parameters: a group or a parameter."""

    key: str
    param: RosParameter | None = None
    children: tuple[Node, ...] = field(default=())


def tree(params: tuple[RosParameter, ...]) -> tuple[Node, ...]:
    """The parameters nested by their dotted names, in first-appearance order."""
    root: dict[str, object] = {}
    for p in params:
        node = root
        *groups, leaf = p.name.split(".")
        for g in groups:
            child = node.setdefault(g, {})
            assert isinstance(child, dict), p.name
            node = child
        node[leaf] = p
    return _nodes(root)


def _nodes(level: dict[str, object]) -> tuple[Node, ...]:
    return tuple(Node(k, v) if isinstance(v, RosParameter) else Node(k, None, _nodes(v))
                 for k, v in level.items() if isinstance(v, RosParameter | dict))


def _strings(items: list[str] | tuple[str, ...]) -> str:
    return "[" + ", ".join(json.dumps(i) for i in items) + "]"


def _bool(value: bool) -> str:
    return "true" if value else "false"


def _gt0() -> tuple[Rule, ...]:
    return (gt("0.0"),)


def parameters(robot: Robot, kin: Parameters | None, postures: tuple[PostureView, ...],
               safety: SafetyView | None) -> tuple[RosParameter, ...]:
    """Every ROS parameter of this robot's controller, in the order they are documented."""
    return (*_structure(robot), *_wheels(robot, kin), *_saturation(robot), *_command(robot),
            *_postures(postures), *_safety(robot, safety), *_sim(robot))


def _structure(robot: Robot) -> Iterator[RosParameter]:
    w = robot.wheels
    positions: dict[str, list[str]] = {}
    for wheel in w.wheels:
        positions.setdefault(wheel.position, []).append(wheel.joint)
    for position, joints in positions.items():
        if w.type and w.type.grouped:
            yield RosParameter(f"wheel_joints.{position}", "string_array", _strings(joints),
                               f"Wheel joints on the {position} side.", STRUCTURAL, (UNIQUE,))
        else:
            yield RosParameter(f"wheel_joints.{position}", "string", json.dumps(joints[0]),
                               f"Wheel joint at position {position}.", STRUCTURAL)
    yield RosParameter("joints", "string_array", _strings(robot.joints),
                       "Non-wheel motor joints, in command order.", STRUCTURAL, (UNIQUE,))
    yield RosParameter("distributor_names", "string_array", _strings(robot.distributors),
                       "Power distributors.", STRUCTURAL)
    yield RosParameter("second_encoder_joints", "string_array",
                       _strings(robot.second_encoder_joints),
                       "Motor joints with a secondary encoder.", STRUCTURAL)
    yield RosParameter("feet_type", "string", json.dumps(w.drive), "Wheel IK type.", STRUCTURAL,
                       (one_of(drives.NAMES),))
    yield RosParameter("sim", "bool", _bool(robot.hardware.sim), "Simulation interfaces: "
                       "velocity wheels, effort joints with a PD law.", STRUCTURAL)


def _wheels(robot: Robot, kin: Parameters | None) -> Iterator[RosParameter]:
    w = robot.wheels
    if kin is None:
        return
    src = kin.sources
    yield RosParameter("wheel_rad", "double", yaml_double(kin.radius), "Wheel radius [m].",
                       rules=_gt0(), core="wheel_rad", note=f"[m] ({src.get('radius')})",
                       unit="m")
    fixed = w.kinematics != "posture"  # the fixed geometry is used (J(q) does not need it)
    unused = "" if fixed else " Not used: wheels.kinematics is posture (J(q) from the URDF " \
        "chains)."
    if kin.driveshaft_x is not None and kin.driveshaft_y is not None:
        yield RosParameter("driveshaft_x", "double", yaml_double(kin.driveshaft_x),
                           "Longitudinal offset of the wheel contact points from the base "
                           f"centre [m].{unused}", rules=_gt0(), core="driveshaft_x",
                           note=f"[m] ({src.get('driveshaft_x')})", unit="m", checked=fixed)
        yield RosParameter("driveshaft_y", "double", yaml_double(kin.driveshaft_y),
                           "Lateral offset of the wheel contact points from the base centre "
                           f"[m].{unused}", rules=_gt0(), core="driveshaft_y",
                           note=f"[m] ({src.get('driveshaft_y')})", unit="m", checked=fixed)
        yield RosParameter("mecanum_angle", "double", yaml_double(kin.mecanum_angle or 0.0),
                           "Angle between the wheel axis and the contact roller axis [deg]; "
                           f"135 = X pattern.{unused}",
                           rules=(bounds(*map(repr, drives.Mecanum.ANGLE_RANGE)), ROLLER_ANGLE),
                           core="mecanum_angle", note=f"[deg] ({src.get('mecanum_angle')})",
                           unit="deg", checked=fixed)
    if kin.track_width is not None:
        yield RosParameter("track_width", "double", yaml_double(kin.track_width),
                           "Distance between the left and right wheel contact lines [m].",
                           rules=_gt0(), core="track_width",
                           note=f"[m] ({src.get('track_width')})", unit="m")
    limits = {"x": w.twist_limits.x, "y": w.twist_limits.y, "z": w.twist_limits.z}
    for axis in w.type.axes if w.type else "xz":
        unit = "rad/s" if axis == "z" else "m/s"
        what = "angular.z" if axis == "z" else f"linear.{axis}"
        yield RosParameter(f"twist_max_{axis}", "double", yaml_double(limits[axis]),
                           f"Limit of |{what}| of the twist command [{unit}]; 0 disables the "
                           "axis.", rules=(gt_eq("0.0"),),
                           core=f"twist_limit_{axis}", note=f"[{unit}]", unit=unit)
    yield from _motion_limits(w)
    f = w.twist_filter
    yield RosParameter("velocity_lpf.enabled", "bool", _bool(f.enabled),
                       "Low-pass filter the clamped twist before the IK.", core="lpf_enabled")
    yield RosParameter("velocity_lpf.cutoff_freq", "double", yaml_double(f.cutoff_frequency),
                       "Cutoff frequency of the twist filter [Hz].", rules=_gt0(),
                       core="lpf_cutoff_freq", note="[Hz]", unit="Hz")
    yield RosParameter("wheel_mode", "string", json.dumps(w.mode), "Wheel mode on activation: "
                       "ik (~/twist_cmd) or direct (~/direct_wheels_cmd); ~/set_wheel_mode "
                       "switches.", rules=(one_of(("ik", "direct")),),
                       core="wheel_mode_direct", core_expr='{v} == "direct"', cpp_type="bool",
                       cpp_default=_bool(w.mode == "direct"))


# What a wheel rate beyond its limit does (wheels.saturation): the values and the enumerators.
SATURATIONS = (Choice("scale_twist", "kScaleTwist"), Choice("clamp_wheels", "kClampWheels"))


def _saturation(robot: Robot) -> Iterator[RosParameter]:
    """wheel_saturation and its margin, for every robot with wheels (IK and direct mode)."""
    if not robot.wheels.wheels:
        return
    s = robot.wheels.saturation
    assert tuple(c.value for c in SATURATIONS) == wheel_saturation.MODES
    yield RosParameter("wheel_saturation", "string", json.dumps(s.mode),
                       "A wheel rate beyond its velocity limit: scale_twist scales the whole "
                       "twist (or direct wheel vector) by min_i w_max,i / |w_i|, keeping the "
                       "direction; clamp_wheels clamps each wheel alone.",
                       rules=(one_of(wheel_saturation.MODES),), core="wheel_saturation",
                       choices=SATURATIONS, enum="WheelSaturation")
    yield RosParameter("wheel_saturation_margin", "double", yaml_double(s.margin),
                       "Share of each wheel's velocity limit kept in reserve: w_max,i = "
                       "(1 - margin) limit_i.",
                       rules=(bounds("0.0", repr(wheel_saturation.MAX_MARGIN)),),
                       core="saturation_margin")


# (description key, ROS name as ros2_controllers' speed limiter, core member, meaning)
MOTION_LIMITS = (
    ("acceleration", "max_acceleration", "accel_limit",
     "Largest |d/dt| of a step away from zero (or from rest)"),
    ("deceleration", "max_deceleration", "decel_limit",
     "Largest |d/dt| of a step towards zero (braking, reversing, a stop on a timeout or lost "
     "stream); 0: the acceleration bounds it"),
    ("jerk", "max_jerk", "jerk_limit", "Largest |d2/dt2| (the output reaches its target "
     "without overshoot)"),
)


def _motion_limits(w: Wheels) -> Iterator[RosParameter]:
    """motion_limits.<axis>.max_acceleration/max_deceleration/max_jerk, when declared."""
    if not w.motion_limits.declared or w.type is None:
        return
    for axis in w.type.axes:
        limits = w.motion_limits.axis(axis)
        what = "angular.z" if axis == "z" else f"linear.{axis}"
        for (key, name, core, text), unit in zip(MOTION_LIMITS, UNITS[axis], strict=True):
            yield RosParameter(f"motion_limits.{axis}.{name}", "double",
                               yaml_double(getattr(limits, key)),
                               f"{text} of {what} [{unit}]; 0: not limited.",
                               rules=(gt_eq("0.0"),), core=f"{core}_{axis}", note=f"[{unit}]",
                               unit=unit)


# What a twist stream loss does (command.on_stream_loss): the values and the core's enumerators.
STREAM_LOSS = (Choice("inactive", "kInactive"), Choice("stop", "kStop"))


def _command(robot: Robot) -> Iterator[RosParameter]:
    c, w = robot.command, robot.wheels
    yield RosParameter("input_frequency", "int", str(int(c.input_frequency)),
                       "Expected twist command rate [Hz]; one period is the twist deadline.",
                       CONFIGURE, (gt("0"),), "input_frequency",
                       "static_cast<double>({v})", "[Hz]", cpp_type="double", unit="Hz")
    yield RosParameter("BestEffort_QOS", "bool", _bool(c.best_effort_qos),
                       "Subscribe to ~/twist_cmd with BestEffort (true) or Reliable (false) QoS.",
                       CONFIGURE)
    yield RosParameter("deadline_qos", "bool", _bool(c.deadline_qos),
                       "Request a DDS deadline of one input period on ~/twist_cmd and count its "
                       "misses; the publisher must offer a deadline no longer than that.",
                       CONFIGURE)
    yield RosParameter("deadline_misses_to_inactive", "int", str(c.deadline_misses_to_inactive),
                       "Consecutive twist deadline misses in ACTIVE (ik mode) that make the "
                       "controller INACTIVE.", rules=(gt_eq("1", "std::uint32_t"),),
                       core="deadline_misses_to_inactive", cpp_type="std::uint32_t",
                       core_expr="static_cast<std::uint32_t>(std::max<std::int64_t>(1, {v}))")
    yield RosParameter("on_stream_loss", "string", json.dumps(c.on_stream_loss),
                       "What deadline_misses_to_inactive consecutive misses do: inactive "
                       "(INACTIVE until ~/activate_srv) or stop (brake to zero, resume when "
                       "twists return).", rules=(one_of(tuple(s.value for s in STREAM_LOSS)),),
                       core="on_stream_loss", choices=STREAM_LOSS, enum="StreamLoss")
    if w.wheels:
        yield RosParameter("safety.wheels_reference_timeout", "double",
                           yaml_double(c.wheels_reference_timeout),
                           "In ACTIVE: no twist (ik) or direct wheel command (direct) for this "
                           "long stops the wheels [s].", rules=_gt0(),
                           core="wheels_reference_timeout", note="[s]", unit="s")
    if robot.joints:
        yield RosParameter("safety.joints_reference_timeout", "double",
                           yaml_double(c.joints_reference_timeout),
                           "In ACTIVE, after a first ~/joints_reference: none for this long holds "
                           "the last position with velocity and effort 0 [s].", rules=_gt0(),
                           core="joints_reference_timeout", note="[s]", unit="s")
    if robot.publish.pose and w.has_ik:
        yield RosParameter("pub_odom", "bool", _bool(robot.publish.odometry),
                           "Publish ~/odom (nav_msgs/Odometry: the integrated pose, the twist "
                           "and their covariances) and the odom transform.")
        yield from _odometry(robot)
    else:
        yield RosParameter("pub_odom", "bool", _bool(robot.publish.odometry and w.has_ik),
                           "Publish ~/odom (TwistStamped) from the measured wheel velocities.")
    yield RosParameter("pub_performance", "bool",
                       _bool(robot.publish.performance and not robot.hardware.sim),
                       "Publish ~/performance (CAN packet loss, cycle duration).")
    yield from _publish_rates(robot)


def _publish_rates(robot: Robot) -> Iterator[RosParameter]:
    """publish.rates: one rate per state topic this controller publishes."""
    enabled = {e.key for e in endpoints.enabled(features(robot))}
    for e in endpoints.rated_publishers():
        if e.key in enabled:
            yield RosParameter(e.rate_parameter, "double", yaml_double(robot.publish.rate(e.key)),
                               f"Rate of {e.name} [Hz]; 0: every cycle.",
                               CONFIGURE, (gt_eq("0.0"),), note="[Hz]", unit="Hz",
                               checked=False)


# Where the odometry's wheel rates come from (odometry.source): values and the core's enumerators.
ODOMETRY_SOURCES = (Choice("position", "kPosition"), Choice("velocity", "kVelocity"),
                    Choice("open_loop", "kOpenLoop"))


def _odometry(robot: Robot) -> Iterator[RosParameter]:
    o = robot.odometry
    yield RosParameter("odometry.source", "string", json.dumps(o.source),
                       "Wheel rates of the odometry: position (position deltas over each "
                       "period), velocity (measured velocities) or open_loop (commands).",
                       rules=(one_of(tuple(c.value for c in ODOMETRY_SOURCES)),),
                       core="odometry_source", choices=ODOMETRY_SOURCES, enum="OdometrySource")
    yield RosParameter("odometry.wheel_rate_noise", "double", yaml_double(o.wheel_rate_noise),
                       "Standard deviation of one measured wheel rate [rad/s]; the covariances "
                       "follow through the kinematics.", rules=(gt_eq("0.0"),),
                       core="odometry_wheel_rate_noise", note="[rad/s]", unit="rad/s")
    frames = (("odom_frame_id", o.odom_frame_id, "The odometry frame (~/odom header.frame_id)."),
              ("base_frame_id", o.base_frame_id or robot.urdf.base_link,
               "The robot frame (~/odom child_frame_id)."),
              ("tf_frame_prefix", o.tf_frame_prefix,
               "Prefix of both frames in ~/odom and /tf (several robots on one network): "
               "empty none, ~ the controller's namespace, else as given (a trailing / added)."))
    for name, value, text in frames:
        yield RosParameter(name, "string", json.dumps(value), text, CONFIGURE)
    yield RosParameter("enable_odom_tf", "bool", _bool(o.enable_odom_tf),
                       "Publish the odom -> base transform on /tf.", CONFIGURE)
    yield RosParameter("odom_publish_rate", "double", yaml_double(o.publish_rate),
                       "Rate of ~/odom and /tf [Hz]; 0: every cycle (the pose is integrated "
                       "every cycle either way).", CONFIGURE, (gt_eq("0.0"),), note="[Hz]",
                       unit="Hz", checked=False)


def _postures(postures: tuple[PostureView, ...]) -> Iterator[RosParameter]:
    for p in postures:
        for s in p.segments:
            of = p.name if s.param == p.name else f"{p.name} (waypoint {s.index + 1})"
            yield RosParameter(f"{s.param}_duration", "double", s.duration,
                               f"Duration of the transition to {of} [s]; stretched when a joint "
                               "would exceed its URDF velocity limit.",
                               rules=_gt0(),
                               core=_duration(p.index, s.index), note="[s]",
                               unit="s")
        yield RosParameter(f"{p.name}_end_kp_scale", "double", p.end_kp_scale,
                           f"kp_scale of the joints once {p.name} is reached.",
                           rules=(bounds("0.0", "1.0"),),
                           core=_gain(p.index, "kp"))
        yield RosParameter(f"{p.name}_end_kd_scale", "double", p.end_kd_scale,
                           f"kd_scale of the joints once {p.name} is reached.",
                           rules=(bounds("0.0", "1.0"),),
                           core=_gain(p.index, "kd"))
    for p in postures:
        for s in p.segments:
            for t in s.targets:
                yield RosParameter(f"joint_targets.{t.joint}.q_{s.param}", "double", t.yaml,
                                   f"Target of {t.joint} in {s.param} [rad or m].",
                                   rules=(within_joint_limits(t.index, t.lower, t.upper),),
                                   core=_target(p.index, s.index, t.index))


# What CRITICAL does (safety.critical_strategy): the values and the core's enumerators.
CRITICAL_STRATEGIES = (Choice("damping", "kDamping"), Choice("default_config", "kDefaultConfig"),
                       Choice("stop", "kStop"))


def _safety(robot: Robot, s: SafetyView | None) -> Iterator[RosParameter]:
    if s is None:
        return
    yield RosParameter("safety.enabled", "bool", _bool(s.enabled),
                       "Run the safety supervisor.", core="safety.enabled")
    # No ROS validators (as the hand-written controller); the core needs finite numbers and
    # hystereses >= 0 (not a gt_eq<> for ROS: that would change the parameter definitions).
    hysteresis = Rule("std::isfinite({x}) && {x} >= 0.0", "a finite number >= 0")
    rows = [
        ("temp_warning_threshold", s.temp_warning_threshold,
         "Motor temperature above which the state is WARNING [degC].", "degC", FINITE),
        ("temp_critical_threshold", s.temp_critical_threshold,
         "Motor temperature above which the state is CRITICAL [degC].", "degC", FINITE),
        ("temp_recovery_hysteresis", s.temp_recovery_hysteresis,
         "WARNING and STOPPED clear below temp_warning_threshold minus this [degC].", "degC",
         hysteresis),
        ("battery_min_voltage", s.battery_min_voltage,
         "Distributor voltage below which the state is CRITICAL [V].", "V", FINITE),
        ("volt_recovery_hysteresis", s.volt_recovery_hysteresis,
         "STOPPED clears above battery_min_voltage plus this [V].", "V", hysteresis),
    ]
    for name, value, text, unit, rule in rows:
        yield RosParameter(f"safety.{name}", "double", value, text, rules=(rule,),
                           core=f"safety.{name}", note=f"[{unit}]", unit=unit)
    yield RosParameter("safety.ema_window_samples", "int", str(s.ema_window_samples),
                       "N of the moving average (alpha = 2/(N+1)); the first N samples only "
                       "fill it.", rules=(gt_eq("1", "std::int64_t"),),
                       core="safety.ema_window_samples", core_expr="static_cast<std::int64_t>({v})")
    yield RosParameter("safety.critical_strategy", "string", json.dumps(s.strategy),
                       "What CRITICAL does: damping, default_config or stop.",
                       rules=(one_of(tuple(c.value for c in CRITICAL_STRATEGIES)),),
                       core="safety.critical_strategy", choices=CRITICAL_STRATEGIES,
                       enum="CriticalStrategy")
    yield RosParameter("safety.damping_duration", "double", s.damping_duration,
                       "Duration of the damping and default_config strategies [s].",
                       rules=_gt0(), core="safety.damping_duration", note="[s]", unit="s")
    yield RosParameter("safety.heartbeat_timeout", "double", s.heartbeat_timeout,
                       "A heartbeat older than this is CRITICAL, once one arrived; 0: no "
                       "heartbeat (read on configure: subscribes when > 0) [s].",
                       rules=(gt_eq("0.0"),), core="safety.heartbeat_timeout", note="[s]",
                       unit="s")
    yield RosParameter("safety.heartbeat_topic", "string", json.dumps(s.heartbeat_topic),
                       "The heartbeat topic (std_msgs/Empty, BestEffort).", CONFIGURE)
    for t in s.default_config:
        lower, upper = limits_literals(robot, t.joint)
        yield RosParameter(f"safety.default_config.{t.joint}.q", "double", t.yaml,
                           f"default_config strategy: target of {t.joint} [rad or m].",
                           rules=(within_joint_limits(t.index, lower, upper),),
                           core=_default_config(t.index))


def _sim(robot: Robot) -> Iterator[RosParameter]:
    if not robot.hardware.sim:
        return
    yield RosParameter("sim_kp", "double", yaml_double(robot.hardware.sim_kp),
                       "sim mode: PD proportional gain of the joints [Nm/rad] (scaled by "
                       "kp_scale, as on the hardware).", rules=(gt_eq("0.0"),),
                       core="sim_kp")
    yield RosParameter("sim_kd", "double", yaml_double(robot.hardware.sim_kd),
                       "sim mode: PD derivative gain of the joints [Nm s/rad] (scaled by "
                       "kd_scale).", rules=(gt_eq("0.0"),), core="sim_kd")


# --- core::Params, rendered from the rows --------------------------------------------------

@dataclass(frozen=True)
class CoreMember:
    """One member of core::Params or core::SafetyParams."""

    type: str
    name: str
    default: str  # C++ initializer
    unit: str = ""


@dataclass(frozen=True)
class CoreCheck:
    """One rule of one parameter: `condition` holds for a valid value."""

    condition: str
    message: str


@dataclass(frozen=True)
class PostureDefaults:
    """One posture's core::PostureParams initializer, padded to the most segments."""

    name: str
    durations: tuple[str, ...]
    targets: tuple[tuple[str, ...], ...]
    end_kp_scale: str
    end_kd_scale: str


@dataclass(frozen=True)
class CoreParams:
    members: tuple[CoreMember, ...]  # core::Params' own scalars, in row order
    safety: tuple[CoreMember, ...]  # core::SafetyParams' scalars
    default_config: tuple[str, ...]  # core::SafetyParams::default_config
    postures: tuple[PostureDefaults, ...]
    checks: tuple[CoreCheck, ...]  # every rule the core checks, in row order
    enums: tuple[tuple[str, tuple[Choice, ...]], ...]  # (name, enumerators in value order)


def _core_only(rows: tuple[RosParameter, ...]) -> Iterator[RosParameter]:
    """Members the core has without a ROS parameter: vy's limit, 0 without a lateral axis."""
    cores = {r.core for r in rows}
    if "twist_limit_x" in cores and "twist_limit_y" not in cores:
        yield RosParameter("twist_max_y", "double", "0.0", "", rules=(gt_eq("0.0"),),
                           core="twist_limit_y", unit="m/s")
    for (_, name, core, _), unit in zip(MOTION_LIMITS, UNITS["y"], strict=True):
        if f"{core}_x" in cores and f"{core}_y" not in cores:
            yield RosParameter(f"motion_limits.y.{name}", "double", "0.0", "",
                               rules=(gt_eq("0.0"),), core=f"{core}_y", unit=unit)


def _duration(posture: int, segment: int) -> str:
    return f"postures[{posture}].duration[{segment}]"


def _target(posture: int, segment: int, joint: int) -> str:
    return f"postures[{posture}].target[{segment}][{joint}]"


def _gain(posture: int, which: str) -> str:
    return f"postures[{posture}].end_{which}_scale"


def _default_config(joint: int) -> str:
    return f"safety.default_config[{joint}]"


def core_params(robot: Robot, rows: tuple[RosParameter, ...], postures: tuple[PostureView, ...],
                max_segments: int) -> CoreParams:
    """core::Params as the rows define it: members, defaults, checks and enums."""
    ordered = list(rows)
    extra = tuple(_core_only(rows))
    if extra:  # after twist_max_x, where the mecanum robots have theirs
        at = next(i for i, r in enumerate(ordered) if r.core == "twist_limit_x") + 1
        ordered[at:at] = extra
    plain = [r for r in ordered if r.core and "[" not in r.core]
    by_core = {r.core: r for r in ordered if r.core}

    def value(core: str) -> str:
        r = by_core.get(core)
        return r.core_default if r else "0.0"  # a segment or joint it does not have: unused

    joints = range(len(robot.joints))
    return CoreParams(
        tuple(_member(r) for r in plain if not r.core.startswith("safety.")),
        tuple(_member(r, "safety.") for r in plain if r.core.startswith("safety.")),
        tuple(value(_default_config(j)) for j in joints if _default_config(j) in by_core),
        tuple(PostureDefaults(
            p.name, tuple(value(_duration(p.index, k)) for k in range(max_segments)),
            tuple(tuple(value(_target(p.index, k, j)) for j in joints)
                  for k in range(max_segments)),
            value(_gain(p.index, "kp")), value(_gain(p.index, "kd"))) for p in postures),
        tuple(CoreCheck(rule.check(f"p.{r.core}"), f"{r.name} must be {rule.text}")
              for r in ordered if r.core and r.checked for rule in r.rules if rule.cpp),
        tuple((r.enum, r.choices) for r in ordered if r.enum))


def _member(r: RosParameter, prefix: str = "") -> CoreMember:
    return CoreMember(r.core_type, r.core.removeprefix(prefix), r.core_default, r.unit)
