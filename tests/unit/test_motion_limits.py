"""generator/model/motion_limits.py and what follows from it: the model of wheels.motion_limits,
the feature, the parameter rows (ROS names, defaults, bounds, core members) and the schema."""

from __future__ import annotations

import dataclasses
from functools import cache
from pathlib import Path

import pytest

from generator.kinematics.derive import Kinematics
from generator.model.features import features
from generator.model.motion_limits import AxisLimits, MotionLimits, motion_limits
from generator.model.robot import Robot
from generator.pipeline import describe
from generator.render.view import ControllerView, controller_view
from generator.source import schema

ROOT = Path(__file__).resolve().parents[2]
DECLARED = {"x": {"acceleration": 1.0, "deceleration": 2.5, "jerk": 10.0},
            "z": {"acceleration": 3.0}}


@cache
def _described(name: str) -> tuple[Robot, Kinematics]:
    d = describe(ROOT / "robots" / name)
    assert d.ok and d.robot is not None and d.kinematics is not None
    return d.robot, d.kinematics


def _limited(name: str, limits: MotionLimits) -> ControllerView:
    """The example `name` with `limits` declared."""
    robot, kin = _described(name)
    wheels = dataclasses.replace(robot.wheels, motion_limits=limits)
    return controller_view(dataclasses.replace(robot, wheels=wheels), kin)


def test_the_model_reads_every_declared_bound_and_zero_elsewhere() -> None:
    m = motion_limits({"motion_limits": DECLARED})
    assert m.x == AxisLimits(1.0, 2.5, 10.0)
    assert m.y == AxisLimits(0.0, 0.0, 0.0) and not m.y.limited
    assert m.z == AxisLimits(3.0, 0.0, 0.0) and m.z.limited
    assert m.declared
    assert not motion_limits({}).declared
    assert not motion_limits({"motion_limits": {"x": {"jerk": 0.0}}}).declared  # 0: no bound


@pytest.mark.parametrize("name", ["omnicar", "omniquad", "quadruped", "skidsteer"])
def test_only_an_example_that_declares_bounds_has_the_stage(name: str) -> None:
    robot, kin = _described(name)
    declared = name == "skidsteer"  # x and z declared (robots/skidsteer/robot.yaml)
    assert features(robot).motion_limits == declared
    assert any(r.name.startswith("motion_limits.") for r in
               controller_view(robot, kin).parameters) == declared
    if declared:
        assert robot.wheels.motion_limits.x == AxisLimits(1.5, 3.0, 20.0)


def test_declared_bounds_give_the_feature_and_the_core_concept() -> None:
    v = _limited("omnicar", motion_limits({"motion_limits": DECLARED}))
    assert v.features.motion_limits
    concepts = list(v.core_concepts)
    assert concepts.index("motion_limits") < concepts.index("twist_filter")  # before the filter
    assert "motion_limits" in v.core_tests


def test_the_rows_are_every_axis_of_the_drive_with_its_bounds() -> None:
    v = _limited("omnicar", motion_limits({"motion_limits": DECLARED}))
    rows = {r.name: r for r in v.parameters if r.name.startswith("motion_limits.")}
    assert list(rows) == [f"motion_limits.{a}.{q}" for a in "xyz"
                          for q in ("max_acceleration", "max_deceleration", "max_jerk")]
    x = rows["motion_limits.x.max_deceleration"]
    assert (x.default, x.core, x.unit, x.validation) == ("2.5", "decel_limit_x", "m/s^2",
                                                          (("gt_eq<>", "[0.0]"),))
    assert rows["motion_limits.z.max_jerk"].unit == "rad/s^3"
    assert rows["motion_limits.y.max_acceleration"].default == "0.0"
    checks = {c.message for c in v.core_params.checks}
    assert "motion_limits.x.max_jerk must be a finite number >= 0.0" in checks


def test_a_drive_without_a_lateral_axis_has_vy_bounds_in_the_core_only() -> None:
    v = _limited("skidsteer", motion_limits({"motion_limits": DECLARED}))
    names = {r.name for r in v.parameters}
    assert "motion_limits.x.max_jerk" in names and "motion_limits.y.max_jerk" not in names
    members = {m.name: m.default for m in v.core_params.members}
    assert members["jerk_limit_x"] == "10.0"
    assert members["accel_limit_y"] == members["decel_limit_y"] == members["jerk_limit_y"] == "0.0"


def test_the_schema_bounds_every_quantity_and_refuses_unknown_keys() -> None:
    wheels = schema.schema()["properties"]["wheels"]
    node = wheels["properties"]["motion_limits"]
    assert list(node["properties"]) == ["x", "y", "z"]
    for axis in node["properties"].values():
        assert axis["additionalProperties"] is False
        assert list(axis["properties"]) == ["acceleration", "deceleration", "jerk"]
        assert all(q["minimum"] == 0 for q in axis["properties"].values())
    no_ik = wheels["allOf"][-1]["then"]["properties"]
    assert no_ik["motion_limits"] == {"not": {}}


def test_the_stage_order_is_one_in_the_readme_the_core_and_the_tests() -> None:
    limited = _limited("omnicar", motion_limits({"motion_limits": DECLARED}))
    assert [s.name for s in limited.twist_stages] == [
        "clamp", "rate and jerk limits", "filter", "IK", "saturation"]
    robot, kin = _described("omnicar")
    names = [s.name for s in controller_view(robot, kin).twist_stages]
    assert names == ["clamp", "filter", "IK", "saturation"]
    package = ROOT / "generated" / "omnicar" / "omnicar_controller"
    readme = (package / "README.md").read_text(encoding="utf-8")
    listed = [f"{i}. **{n}**" for i, n in enumerate(names, 1)]
    assert all(line in readme for line in listed)
    assert [readme.index(line) for line in listed] == sorted(readme.index(x) for x in listed)
    numbered = ", ".join(f"{i}. {n}" for i, n in enumerate(names, 1))
    core = (package / "include" / "omnicar_controller" / "core.hpp").read_text(encoding="utf-8")
    assert [n.split(" (")[0] for n in core.split("The twist's stages, in this order: ")[1]
            .split("\n")[0].rstrip(".").split("), ")] == [
        f"{i}. {n}" for i, n in enumerate(names, 1)]
    test = (package / "test" / "test_wheel_saturation.cpp").read_text(encoding="utf-8")
    assert f"// The README's order: {numbered}." in test
