"""generator/model/wheel_saturation.py and what follows from it: the model of wheels.saturation,
each wheel's limit (motor table and URDF), the parameter rows and the debug topics."""

from __future__ import annotations

import math

from examples import robot, view

from generator.model import endpoints
from generator.model.features import features
from generator.model.wheel_saturation import WheelSaturation, wheel_limit, wheel_saturation
from generator.render.parameters import SATURATIONS


def test_the_model_reads_the_mode_and_the_margin_with_their_defaults() -> None:
    assert wheel_saturation({}) == WheelSaturation("scale_twist", 0.0)
    assert wheel_saturation({}).scales
    s = wheel_saturation({"saturation": "clamp_wheels", "saturation_margin": 0.2})
    assert (s.mode, s.margin, s.scales) == ("clamp_wheels", 0.2, False)


def test_a_wheels_limit_is_the_smaller_of_the_urdf_and_the_motor_table() -> None:
    assert wheel_limit(30.0, 20.0) == 20.0
    assert wheel_limit(30.0, 0.0) == 30.0  # 0: the driver's "no limit"
    assert wheel_limit(None, 12.0) == 12.0
    assert wheel_limit(None, None) is None and wheel_limit(0.0, 0.0) is None


def test_the_examples_wheels_are_limited_where_their_urdf_and_table_say() -> None:
    for name in ("omnicar", "omniquad", "skidsteer"):
        v = view(name)
        assert v.wheels_limited
        assert {w.saturation_limit for w in v.wheels} == {"30.0"}, name
    assert not view("quadruped").wheels and not view("quadruped").wheels_limited


def test_the_rows_are_the_mode_as_an_enum_and_the_bounded_margin() -> None:
    rows = {r.name: r for r in view("omnicar").parameters}
    mode, margin = rows["wheel_saturation"], rows["wheel_saturation_margin"]
    assert (mode.enum, mode.choices, mode.core_default) == (
        "WheelSaturation", SATURATIONS, "WheelSaturation::kScaleTwist")
    assert margin.validation == (("bounds<>", "[0.0, 0.5]"),)
    assert "wheel_saturation" not in {r.name for r in view("quadruped").parameters}


def test_the_debug_topics_carry_the_scale_and_the_limited_twist() -> None:
    keys = {e.key: e for e in endpoints.enabled(features(robot("omnicar")))}
    assert keys["limited_twist"].name == "~/debug/limited_twist"
    assert (keys["limited_twist"].message, keys["limited_twist"].stamped) == ("TwistStamped", True)
    assert (keys["saturation_scale"].package, keys["saturation_scale"].message) == (
        "std_msgs", "Float64")
    quadruped = {e.key for e in endpoints.enabled(features(robot("quadruped")))}
    assert not {"limited_twist", "saturation_scale"} & quadruped
    assert math.isfinite(float(next(w.saturation_limit for w in view("omnicar").wheels)))
