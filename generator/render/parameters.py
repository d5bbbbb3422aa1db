"""The controller's ROS parameters, one row each: name, type, this robot's default, meaning,
validation, and where the core takes it. Part of the view stage. Every place that lists the
parameters renders these rows — the generate_parameter_library definition, the adapter's copy
into core::Params, the ready controllers.yaml and the README table — so they cannot drift.

Names and meanings follow today's hand-written omni_controller (twist_max_*, wheel_mode,
velocity_lpf.*, rest_duration, joint_targets.<joint>.q_rest, safety.*, ...).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass, field

from generator.base.literals import yaml_double
from generator.kinematics.drives import Parameters
from generator.model import drives
from generator.model.robot import Robot
from generator.render.posture_view import PostureView, SafetyView, limits_literals

STRUCTURAL = "structural"  # read_only: on_configure fails when it differs from the generated one
CONFIGURE = "configure"  # read when the controller is configured (QoS, subscriptions)
RUNTIME = "runtime"  # tunable while running (handed over as a whole Config)


@dataclass(frozen=True)
class RosParameter:
    name: str  # dotted ROS name
    type: str  # generate_parameter_library type
    default: str  # YAML literal (this robot's value)
    description: str
    when: str = RUNTIME
    validation: tuple[tuple[str, str], ...] = ()  # (validator, YAML arguments)
    core: str = ""  # the core::Params member it sets ("" = the adapter's own)
    core_expr: str = "{v}"  # C++ expression of the value, {v} = the parameter
    note: str = ""  # comment in the generated controllers.yaml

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

    def to_core(self) -> str:
        """The C++ expression of the value, reading from `params`."""
        return self.core_expr.replace("{v}", f"params.{self.member}")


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


def _gt0() -> tuple[tuple[str, str], ...]:
    return (("gt<>", "[0.0]"),)


def _bounds(lower: str, upper: str) -> tuple[tuple[str, str], ...]:
    return (("bounds<>", f"[{lower}, {upper}]"),) if lower and upper else ()


def parameters(robot: Robot, kin: Parameters | None, postures: tuple[PostureView, ...],
               safety: SafetyView | None) -> tuple[RosParameter, ...]:
    """Every ROS parameter of this robot's controller, in the order they are documented."""
    return (*_structure(robot), *_wheels(robot, kin), *_command(robot),
            *_postures(postures), *_safety(robot, safety), *_sim(robot))


def _structure(robot: Robot) -> Iterator[RosParameter]:
    w = robot.wheels
    positions: dict[str, list[str]] = {}
    for wheel in w.wheels:
        positions.setdefault(wheel.position, []).append(wheel.joint)
    for position, joints in positions.items():
        if w.type and w.type.grouped:
            yield RosParameter(f"wheel_joints.{position}", "string_array", _strings(joints),
                               f"Wheel joints on the {position} side.", STRUCTURAL,
                               (("unique<>", "null"),))
        else:
            yield RosParameter(f"wheel_joints.{position}", "string", json.dumps(joints[0]),
                               f"Wheel joint at position {position}.", STRUCTURAL)
    yield RosParameter("joints", "string_array", _strings(robot.joints),
                       "Non-wheel motor joints, in command order.", STRUCTURAL,
                       (("unique<>", "null"),))
    yield RosParameter("distributor_names", "string_array", _strings(robot.distributors),
                       "Power distributors.", STRUCTURAL)
    yield RosParameter("second_encoder_joints", "string_array",
                       _strings(robot.second_encoder_joints),
                       "Motor joints with a secondary encoder.", STRUCTURAL)
    yield RosParameter("feet_type", "string", json.dumps(w.drive), "Wheel IK type.", STRUCTURAL,
                       (("one_of<>", json.dumps([list(drives.NAMES)])),))
    yield RosParameter("sim", "bool", _bool(robot.hardware.sim), "Simulation interfaces: "
                       "velocity wheels, effort joints with a PD law.", STRUCTURAL)


def _wheels(robot: Robot, kin: Parameters | None) -> Iterator[RosParameter]:
    w = robot.wheels
    if kin is None:
        return
    src = kin.sources
    yield RosParameter("wheel_rad", "double", yaml_double(kin.radius), "Wheel radius [m].",
                       validation=_gt0(), core="wheel_rad", note=f"[m] ({src.get('radius')})")
    unused = " Not used: wheels.kinematics is posture (J(q) from the URDF chains)." \
        if w.kinematics == "posture" else ""
    if kin.driveshaft_x is not None and kin.driveshaft_y is not None:
        yield RosParameter("driveshaft_x", "double", yaml_double(kin.driveshaft_x),
                           "Longitudinal offset of the wheel contact points from the base "
                           f"centre [m].{unused}", validation=_gt0(), core="driveshaft_x",
                           note=f"[m] ({src.get('driveshaft_x')})")
        yield RosParameter("driveshaft_y", "double", yaml_double(kin.driveshaft_y),
                           "Lateral offset of the wheel contact points from the base centre "
                           f"[m].{unused}", validation=_gt0(), core="driveshaft_y",
                           note=f"[m] ({src.get('driveshaft_y')})")
        yield RosParameter("mecanum_angle", "double", yaml_double(kin.mecanum_angle or 0.0),
                           "Angle between the wheel axis and the contact roller axis [deg]; "
                           f"135 = X pattern.{unused}", validation=(("bounds<>", "[6.0, 174.0]"),),
                           core="mecanum_angle", note=f"[deg] ({src.get('mecanum_angle')})")
    if kin.track_width is not None:
        yield RosParameter("track_width", "double", yaml_double(kin.track_width),
                           "Distance between the left and right wheel contact lines [m].",
                           validation=_gt0(), core="track_width",
                           note=f"[m] ({src.get('track_width')})")
    limits = {"x": w.twist_limits.x, "y": w.twist_limits.y, "z": w.twist_limits.z}
    for axis in w.type.axes if w.type else "xz":
        unit = "rad/s" if axis == "z" else "m/s"
        what = "angular.z" if axis == "z" else f"linear.{axis}"
        yield RosParameter(f"twist_max_{axis}", "double", yaml_double(limits[axis]),
                           f"Limit of |{what}| of the twist command [{unit}]; 0 disables the "
                           "axis.", validation=(("gt_eq<>", "[0.0]"),),
                           core=f"twist_limit_{axis}", note=f"[{unit}]")
    f = w.twist_filter
    yield RosParameter("velocity_lpf.enabled", "bool", _bool(f.enabled),
                       "Low-pass filter the clamped twist before the IK.", core="lpf_enabled")
    yield RosParameter("velocity_lpf.cutoff_freq", "double", yaml_double(f.cutoff_frequency),
                       "Cutoff frequency of the twist filter [Hz].", validation=_gt0(),
                       core="lpf_cutoff_freq", note="[Hz]")
    yield RosParameter("wheel_mode", "string", json.dumps(w.mode), "Wheel mode on activation: "
                       "ik (~/twist_cmd) or direct (~/direct_wheels_cmd); ~/set_wheel_mode "
                       "switches.", validation=(("one_of<>", '[["ik", "direct"]]'),),
                       core="wheel_mode_direct", core_expr='{v} == "direct"')


def _command(robot: Robot) -> Iterator[RosParameter]:
    c, w = robot.command, robot.wheels
    yield RosParameter("input_frequency", "int", str(int(c.input_frequency)),
                       "Expected twist command rate [Hz]; one period is the twist deadline.",
                       CONFIGURE, (("gt<>", "[0]"),), "input_frequency",
                       "static_cast<double>({v})", "[Hz]")
    yield RosParameter("BestEffort_QOS", "bool", _bool(c.best_effort_qos),
                       "Subscribe to ~/twist_cmd with BestEffort (true) or Reliable (false) QoS.",
                       CONFIGURE)
    yield RosParameter("deadline_qos", "bool", _bool(c.deadline_qos),
                       "Request a DDS deadline of one input period on ~/twist_cmd and count its "
                       "misses; the publisher must offer a deadline no longer than that.",
                       CONFIGURE)
    yield RosParameter("deadline_misses_to_inactive", "int", str(c.deadline_misses_to_inactive),
                       "Consecutive twist deadline misses in ACTIVE (ik mode) that make the "
                       "controller INACTIVE.", validation=(("gt_eq<>", "[1]"),),
                       core="deadline_misses_to_inactive",
                       core_expr="static_cast<std::uint32_t>(std::max<std::int64_t>(1, {v}))")
    if w.wheels:
        yield RosParameter("safety.wheels_reference_timeout", "double",
                           yaml_double(c.wheels_reference_timeout),
                           "In ACTIVE: no twist (ik) or direct wheel command (direct) for this "
                           "long stops the wheels [s].", validation=_gt0(),
                           core="wheels_reference_timeout", note="[s]")
    if robot.joints:
        yield RosParameter("safety.joints_reference_timeout", "double",
                           yaml_double(c.joints_reference_timeout),
                           "In ACTIVE, after a first ~/joints_reference: none for this long holds "
                           "the last position with velocity and effort 0 [s].", validation=_gt0(),
                           core="joints_reference_timeout", note="[s]")
    yield RosParameter("pub_odom", "bool", _bool(robot.publish.odometry and w.has_ik),
                       "Publish ~/odom (TwistStamped) from the measured wheel velocities.")
    yield RosParameter("pub_performance", "bool",
                       _bool(robot.publish.performance and not robot.hardware.sim),
                       "Publish ~/performance (CAN packet loss, cycle duration).")


def _postures(postures: tuple[PostureView, ...]) -> Iterator[RosParameter]:
    for p in postures:
        for s in p.segments:
            of = p.name if s.param == p.name else f"{p.name} (waypoint {s.index + 1})"
            yield RosParameter(f"{s.param}_duration", "double", s.duration,
                               f"Duration of the transition to {of} [s]; stretched when a joint "
                               "would exceed its URDF velocity limit.",
                               validation=(("gt<>", "[0.0]"),),
                               core=f"postures[{p.index}].duration[{s.index}]", note="[s]")
        yield RosParameter(f"{p.name}_end_kp_scale", "double", p.end_kp_scale,
                           f"kp_scale of the joints once {p.name} is reached.",
                           validation=(("bounds<>", "[0.0, 1.0]"),),
                           core=f"postures[{p.index}].end_kp_scale")
        yield RosParameter(f"{p.name}_end_kd_scale", "double", p.end_kd_scale,
                           f"kd_scale of the joints once {p.name} is reached.",
                           validation=(("bounds<>", "[0.0, 1.0]"),),
                           core=f"postures[{p.index}].end_kd_scale")
    for p in postures:
        for s in p.segments:
            for t in s.targets:
                yield RosParameter(f"joint_targets.{t.joint}.q_{s.param}", "double", t.yaml,
                                   f"Target of {t.joint} in {s.param} [rad or m].",
                                   validation=_bounds(t.lower, t.upper),
                                   core=f"postures[{p.index}].target[{s.index}][{t.index}]")


STRATEGY_EXPR = ('{v} == "stop" ? core::CriticalStrategy::kStop : ({v} == "default_config" ? '
                 "core::CriticalStrategy::kDefaultConfig : core::CriticalStrategy::kDamping)")


def _safety(robot: Robot, s: SafetyView | None) -> Iterator[RosParameter]:
    if s is None:
        return
    yield RosParameter("safety.enabled", "bool", _bool(s.enabled),
                       "Run the safety supervisor.", core="safety.enabled")
    rows = [
        ("temp_warning_threshold", s.temp_warning_threshold,
         "Motor temperature above which the state is WARNING [degC].", "[degC]"),
        ("temp_critical_threshold", s.temp_critical_threshold,
         "Motor temperature above which the state is CRITICAL [degC].", "[degC]"),
        ("temp_recovery_hysteresis", s.temp_recovery_hysteresis,
         "WARNING and STOPPED clear below temp_warning_threshold minus this [degC].", "[degC]"),
        ("battery_min_voltage", s.battery_min_voltage,
         "Distributor voltage below which the state is CRITICAL [V].", "[V]"),
        ("volt_recovery_hysteresis", s.volt_recovery_hysteresis,
         "STOPPED clears above battery_min_voltage plus this [V].", "[V]"),
    ]
    for name, value, text, unit in rows:
        yield RosParameter(f"safety.{name}", "double", value, text, core=f"safety.{name}",
                           note=unit)
    yield RosParameter("safety.ema_window_samples", "int", str(s.ema_window_samples),
                       "N of the moving average (alpha = 2/(N+1)); the first N samples only "
                       "fill it.", validation=(("gt_eq<>", "[1]"),),
                       core="safety.ema_window_samples", core_expr="static_cast<std::int64_t>({v})")
    yield RosParameter("safety.critical_strategy", "string", json.dumps(s.strategy),
                       "What CRITICAL does: damping, default_config or stop.",
                       validation=(("one_of<>", '[["damping", "default_config", "stop"]]'),),
                       core="safety.critical_strategy", core_expr=STRATEGY_EXPR)
    yield RosParameter("safety.damping_duration", "double", s.damping_duration,
                       "Duration of the damping and default_config strategies [s].",
                       validation=_gt0(), core="safety.damping_duration", note="[s]")
    yield RosParameter("safety.heartbeat_timeout", "double", s.heartbeat_timeout,
                       "A heartbeat older than this is CRITICAL, once one arrived; 0: no "
                       "heartbeat (read on configure: subscribes when > 0) [s].",
                       validation=(("gt_eq<>", "[0.0]"),), core="safety.heartbeat_timeout",
                       note="[s]")
    yield RosParameter("safety.heartbeat_topic", "string", json.dumps(s.heartbeat_topic),
                       "The heartbeat topic (std_msgs/Empty, BestEffort).", CONFIGURE)
    for t in s.default_config:
        lower, upper = limits_literals(robot, t.joint)
        yield RosParameter(f"safety.default_config.{t.joint}.q", "double", t.yaml,
                           f"default_config strategy: target of {t.joint} [rad or m].",
                           validation=_bounds(lower, upper),
                           core=f"safety.default_config[{t.index}]")


def _sim(robot: Robot) -> Iterator[RosParameter]:
    if not robot.hardware.sim:
        return
    yield RosParameter("sim_kp", "double", yaml_double(robot.hardware.sim_kp),
                       "sim mode: PD proportional gain of the joints [Nm/rad] (scaled by "
                       "kp_scale, as on the hardware).", validation=(("gt_eq<>", "[0.0]"),),
                       core="sim_kp")
    yield RosParameter("sim_kd", "double", yaml_double(robot.hardware.sim_kd),
                       "sim mode: PD derivative gain of the joints [Nm s/rad] (scaled by "
                       "kd_scale).", validation=(("gt_eq<>", "[0.0]"),), core="sim_kd")
