"""generator/model/features.py: the examples' features, their rules and dependencies."""

from __future__ import annotations

import pytest

from generator.model import endpoints
from generator.model.features import Features, features
from tests.unit.test_model import model

EXAMPLES = ("hexacar", "kiwi", "octocar", "omnicar", "omniquad", "quadruped", "skidsteer")


@pytest.mark.parametrize("name", EXAMPLES)
def test_rules_hold(name: str) -> None:
    f = features(model(name))
    assert f.wheel_modes == (f.twist and f.wheels)
    assert not f.postures or f.joints
    assert not f.posture_kinematics or (f.twist and f.joints)
    assert f.safety_strategy == (f.safety and f.joints)
    assert f.holds_wheels == (f.postures or f.safety_strategy)
    assert f.wheel_lock == (f.wheels and f.holds_wheels)
    assert f.trajectory == (f.joints and f.holds_wheels)
    assert f.telemetry != f.sim
    assert not (f.lateral and f.track_width)
    assert not f.odometry or f.twist


def test_examples() -> None:
    enabled = {name: set(features(model(name)).enabled()) for name in EXAMPLES}
    assert {"twist", "lateral", "posture_kinematics", "postures", "safety"} <= enabled["omniquad"]
    assert "track_width" in enabled["skidsteer"] and "joints" not in enabled["skidsteer"]
    assert "twist" not in enabled["quadruped"] and "safety_strategy" in enabled["quadruped"]


def test_endpoints_follow_the_features() -> None:
    none = Features(**{name: False for name in Features.__dataclass_fields__})
    always = {e.key for e in endpoints.enabled(none)}
    assert always == {"joints_state", "joints_command", "activate", "emergency"}
    safety = Features(**{**vars(none), "safety": True})
    assert {e.key for e in endpoints.enabled(safety)} - always == {"heartbeat", "safety_state"}
    assert {e.package for e in endpoints.enabled(safety)} - {endpoints.MESSAGES} == {
        "std_msgs", "std_srvs"}


def test_every_endpoint_names_a_feature() -> None:
    assert {e.feature for e in endpoints.ENDPOINTS} - {""} <= set(Features.__dataclass_fields__)


def test_constants_name_every_feature() -> None:
    f = features(model("omniquad"))
    names = [name for name, _ in f.constants]
    assert len(names) == len(Features.__dataclass_fields__) == len(set(names))
    assert ("kPostureKinematics", f.posture_kinematics) in f.constants
