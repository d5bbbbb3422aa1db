"""generator/render/parameters.py: the parameter rows, their validators for ROS and the core,
and core::Params rendered from them; the schema's bounds held against the rows."""

from __future__ import annotations

import json
from typing import Any

import pytest
from examples import ROOT, view

from generator.render.parameters import (
    FINITE,
    SATURATIONS,
    Choice,
    RosParameter,
    bounds,
    gt,
    gt_eq,
    one_of,
    tree,
    within_joint_limits,
)


def test_rules_render_for_ros_and_for_the_core() -> None:
    assert gt("0.0").gpl == ("gt<>", "[0.0]")
    assert gt("0.0").check("p.x") == "std::isfinite(p.x) && p.x > 0.0"
    assert gt("0").check("p.f") == "std::isfinite(p.f) && p.f > 0.0"  # a double in the core
    assert gt_eq("1", "std::uint32_t").check("p.n") == "p.n >= 1U"
    assert gt_eq("1", "std::uint32_t").gpl == ("gt_eq<>", "[1]")
    assert gt_eq("1", "std::int64_t").check("p.n") == "p.n >= 1"
    assert bounds("6.0", "174.0").check("a") == "a >= 6.0 && a <= 174.0"
    assert bounds("6.0", "174.0").gpl == ("bounds<>", "[6.0, 174.0]")
    assert one_of(("ik", "direct")).gpl == ("one_of<>", '[["ik", "direct"]]')
    assert FINITE.gpl is None  # the core's only: ROS validates nothing here
    assert within_joint_limits(2, "-1.0", "1.0").gpl == ("bounds<>", "[-1.0, 1.0]")
    assert within_joint_limits(2, "", "").gpl is None  # unbounded: no ROS validator
    assert within_joint_limits(2, "", "").check("q") == \
        "q >= kLowerLimit[2] && q <= kUpperLimit[2]"  # the core still refuses NaN


STRATEGY = RosParameter("safety.critical_strategy", "string", '"stop"', "",
                        rules=(one_of(("damping", "default_config", "stop")),),
                        core="safety.critical_strategy",
                        choices=(Choice("damping", "kDamping"),
                                 Choice("default_config", "kDefaultConfig"),
                                 Choice("stop", "kStop")), enum="CriticalStrategy")


def test_an_enum_row_gives_the_core_type_default_and_conversion() -> None:
    assert STRATEGY.core_type == "CriticalStrategy"
    assert STRATEGY.core_default == "CriticalStrategy::kStop"
    assert STRATEGY.to_core() == (
        'params.safety.critical_strategy == "default_config" ? '
        "core::CriticalStrategy::kDefaultConfig : (params.safety.critical_strategy == "
        '"stop" ? core::CriticalStrategy::kStop : core::CriticalStrategy::kDamping)')
    assert STRATEGY.validation == (("one_of<>", '[["damping", "default_config", "stop"]]'),)


def test_number_rows_give_core_literals() -> None:
    misses = RosParameter("n", "int", "10", "", cpp_type="std::uint32_t")
    assert (misses.core_type, misses.core_default) == ("std::uint32_t", "10U")
    rate = RosParameter("f", "int", "100", "", cpp_type="double")
    assert rate.core_default == "100.0"
    assert RosParameter("b", "bool", "true", "").core_type == "bool"


def _row(name: str, robot: str) -> RosParameter:
    return next(r for r in view(robot).parameters if r.name == name)


def test_the_mecanum_angle_rule_is_one_row() -> None:
    row = _row("mecanum_angle", "omnicar")
    assert row.validation == (("bounds<>", "[6.0, 174.0]"),)
    checks = [c for c in view("omnicar").core_params.checks if c.message.startswith(
        "mecanum_angle")]
    assert [c.condition for c in checks] == [
        "p.mecanum_angle >= 6.0 && p.mecanum_angle <= 174.0",
        "std::abs(std::tan(p.mecanum_angle * 0.017453292519943295)) <= 10.0"]
    # posture kinematics: J(q) does not use the fixed geometry, the core does not check it
    assert not _row("mecanum_angle", "omniquad").checked
    assert not any(c.message.startswith(("mecanum_angle", "driveshaft"))
                   for c in view("omniquad").core_params.checks)


def test_core_params_members_follow_the_rows() -> None:
    cp = view("skidsteer").core_params
    assert [(m.type, m.name, m.default) for m in cp.members] == [
        ("double", "wheel_rad", "0.05"), ("double", "track_width", "0.35"),
        ("double", "twist_limit_x", "1.2"), ("double", "twist_limit_y", "0.0"),
        # vy's motion limits: the core's only, 0 (the drive has no lateral axis)
        ("double", "accel_limit_y", "0.0"), ("double", "decel_limit_y", "0.0"),
        ("double", "jerk_limit_y", "0.0"), ("double", "twist_limit_z", "2.0"),
        ("double", "accel_limit_x", "1.5"), ("double", "decel_limit_x", "3.0"),
        ("double", "jerk_limit_x", "20.0"), ("double", "accel_limit_z", "4.0"),
        ("double", "decel_limit_z", "8.0"), ("double", "jerk_limit_z", "0.0"),
        ("bool", "lpf_enabled", "false"),
        ("double", "lpf_cutoff_freq", "1.0"), ("bool", "wheel_mode_direct", "false"),
        ("WheelSaturation", "wheel_saturation", "WheelSaturation::kScaleTwist"),
        ("double", "saturation_margin", "0.0"), ("double", "input_frequency", "100.0"),
        ("std::uint32_t", "deadline_misses_to_inactive", "10U"),
        ("StreamLoss", "on_stream_loss", "StreamLoss::kInactive"),
        ("double", "wheels_reference_timeout", "0.5"), ("double", "sim_kp", "40.0"),
        ("double", "sim_kd", "0.8")]
    # vy's limit is the core's only (differential: no twist_max_y parameter) and checked
    assert "twist_max_y" not in {r.name for r in view("skidsteer").parameters}
    assert any(c.condition == "std::isfinite(p.twist_limit_y) && p.twist_limit_y >= 0.0"
               for c in cp.checks)
    assert cp.safety == () and cp.postures == ()
    assert cp.enums[0] == ("WheelSaturation", SATURATIONS)
    assert [name for name, _ in cp.enums] == ["WheelSaturation", "StreamLoss"]


def test_posture_defaults_are_padded_rows() -> None:
    v = view("omniquad")
    cp = v.core_params
    assert [p.name for p in cp.postures] == [p.name for p in v.postures]
    homing = next(p for p in cp.postures if p.name == "homing")
    assert len(homing.durations) == v.max_segments == 2
    rest = cp.postures[0]
    assert rest.durations[1] == "0.0"  # a segment it does not have: unused
    assert len(cp.default_config) == len(v.joints) == 8
    assert [e[0] for e in cp.enums] == ["WheelSaturation", "StreamLoss", "OdometrySource",
                                        "CriticalStrategy"]
    assert [m.name for m in cp.safety][:3] == ["enabled", "temp_warning_threshold",
                                               "temp_critical_threshold"]


def test_every_row_with_a_core_member_has_a_core_type() -> None:
    for name in ("hexacar", "kiwi", "octocar", "omnicar", "omniquad", "quadruped", "skidsteer"):
        for r in view(name).parameters:
            if r.core:
                assert r.core_type and r.core_default, r.name


def test_tree_nests_by_dotted_name_in_first_appearance_order() -> None:
    rows = (RosParameter("a.b", "bool", "true", ""), RosParameter("c", "bool", "true", ""),
            RosParameter("a.d", "bool", "true", ""))
    nodes = tree(rows)
    assert [n.key for n in nodes] == ["a", "c"]
    assert [c.key for c in nodes[0].children] == ["b", "d"]


# --- the schema's bounds against the rows -------------------------------------------------

SCHEMA = json.loads((ROOT / "schemas" / "robot.schema.json").read_text(encoding="utf-8"))


def _schema(path: tuple[str, ...]) -> dict[str, Any]:
    node: dict[str, Any] = SCHEMA
    for key in path:
        node = node["properties"][key]
    return node


def _interval(node: dict[str, Any]) -> tuple[float, bool, float, bool]:
    """(low, low open, high, high open) of a schema number."""
    low, low_open = node.get("exclusiveMinimum"), True
    if low is None:
        low, low_open = node.get("minimum", float("-inf")), False
    high, high_open = node.get("exclusiveMaximum"), True
    if high is None:
        high, high_open = node.get("maximum", float("inf")), False
    return float(low), low_open, float(high), high_open


def _row_interval(row: RosParameter) -> tuple[float, bool, float, bool]:
    low, low_open, high = float("-inf"), False, float("inf")
    for name, args in row.validation:
        values = json.loads(args)
        if name == "gt<>":
            low, low_open = float(values[0]), True
        elif name == "gt_eq<>":
            low, low_open = float(values[0]), False
        elif name == "bounds<>":
            low, low_open, high = float(values[0]), False, float(values[1])
    return low, low_open, high, False


def _within(inner: tuple[float, bool, float, bool],
            outer: tuple[float, bool, float, bool]) -> bool:
    """Every value of `inner` is in `outer`."""
    lo, lo_open, hi, hi_open = inner
    olo, olo_open, ohi, ohi_open = outer
    low_ok = lo > olo or (lo == olo and (lo_open or not olo_open))
    high_ok = hi < ohi or (hi == ohi and (hi_open or not ohi_open))
    return low_ok and high_ok


# (schema path, robot, parameter): the description value becomes the parameter's default,
# so every value the schema admits must pass the parameter's validators.
BOUNDED = [
    (("wheels", "radius"), "omnicar", "wheel_rad"),
    (("wheels", "driveshaft", "x"), "omnicar", "driveshaft_x"),
    (("wheels", "driveshaft", "y"), "omnicar", "driveshaft_y"),
    (("wheels", "track_width"), "skidsteer", "track_width"),
    (("wheels", "twist_limits", "x"), "omnicar", "twist_max_x"),
    (("wheels", "twist_limits", "y"), "omnicar", "twist_max_y"),
    (("wheels", "twist_limits", "z"), "omnicar", "twist_max_z"),
    (("wheels", "twist_filter", "cutoff_frequency"), "omnicar", "velocity_lpf.cutoff_freq"),
    (("command", "input_frequency"), "omnicar", "input_frequency"),
    (("command", "deadline_misses_to_inactive"), "omnicar", "deadline_misses_to_inactive"),
    (("command", "wheels_reference_timeout"), "omnicar", "safety.wheels_reference_timeout"),
    (("command", "joints_reference_timeout"), "quadruped", "safety.joints_reference_timeout"),
    (("safety", "ema_window_samples"), "quadruped", "safety.ema_window_samples"),
    (("safety", "damping_duration"), "quadruped", "safety.damping_duration"),
    (("safety", "heartbeat_timeout"), "quadruped", "safety.heartbeat_timeout"),
    (("hardware", "sim_gains", "kp"), "skidsteer", "sim_kp"),
    (("hardware", "sim_gains", "kd"), "skidsteer", "sim_kd"),
    (("wheels", "mecanum_angle"), "omnicar", "mecanum_angle"),
]


@pytest.mark.parametrize(("path", "robot", "name"), BOUNDED)
def test_the_schema_admits_only_values_the_row_accepts(path: tuple[str, ...], robot: str,
                                                       name: str) -> None:
    assert _within(_interval(_schema(path)), _row_interval(_row(name, robot)))


@pytest.mark.parametrize(("path", "robot", "name"), [
    (("safety", "critical_strategy"), "quadruped", "safety.critical_strategy"),
    (("wheels", "mode"), "omnicar", "wheel_mode"),
    (("command", "on_stream_loss"), "omnicar", "on_stream_loss"),
])
def test_the_schema_enum_is_the_rows_one_of(path: tuple[str, ...], robot: str,
                                            name: str) -> None:
    (validator, args), = _row(name, robot).validation
    assert validator == "one_of<>"
    assert json.loads(args) == [_schema(path)["enum"]]


def test_a_description_strategy_is_a_core_enumerator() -> None:
    row = _row("safety.critical_strategy", "quadruped")
    assert [c.value for c in row.choices] == _schema(("safety", "critical_strategy"))["enum"]
    assert [c.enumerator for c in row.choices] == ["kDamping", "kDefaultConfig", "kStop"]


def test_a_description_stream_loss_is_a_core_enumerator() -> None:
    row = _row("on_stream_loss", "omnicar")
    assert [c.value for c in row.choices] == _schema(("command", "on_stream_loss"))["enum"]
    assert [c.enumerator for c in row.choices] == ["kInactive", "kStop"]
    # today's examples keep omni_controller's behaviour, and the schema's default is it
    assert (row.default, row.when) == ('"inactive"', "runtime")
    assert _schema(("command", "on_stream_loss"))["default"] == "inactive"
