"""The description schema: a valid draft 2020-12 schema, documented and closed everywhere,
with the seed's defaults; and the translation of its errors into diagnostics."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import jsonschema
import pytest

from generator.source import schema
from generator.source.load import parse_yaml

ROOT = Path(__file__).resolve().parents[2]
MINIMAL = {"schema_version": 1, "name": "mini", "urdf": {"file": "mini.urdf"}}


def walk(node: dict[str, Any], path: str = "") -> Iterator[tuple[str, dict[str, Any]]]:
    """Every value schema of the description (not the if/then overlays), with its path."""
    yield path, node
    for key, sub in node.get("properties", {}).items():
        yield from walk(sub, f"{path}.{key}" if path else key)
    if isinstance(node.get("additionalProperties"), dict):
        yield from walk(node["additionalProperties"], f"{path}.*")
    if isinstance(node.get("items"), dict):
        yield from walk(node["items"], f"{path}[]")
    for i, sub in enumerate(node.get("anyOf", [])):
        yield from walk(sub, f"{path}|{i}")


def test_file_is_the_loaded_schema() -> None:
    assert schema.SCHEMA_FILE == ROOT / "schemas" / "robot.schema.json"
    assert json.loads(schema.SCHEMA_FILE.read_text(encoding="utf-8")) == schema.schema()


def test_is_a_valid_draft_2020_12_schema() -> None:
    s = schema.schema()
    assert s["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(s)
    assert jsonschema.validators.validator_for(s) is jsonschema.Draft202012Validator


def test_every_property_has_a_description() -> None:
    missing = [f"{path}.{key}" for path, node in walk(schema.schema())
               for key, sub in node.get("properties", {}).items() if not sub.get("description")]
    assert missing == []
    assert len([1 for _, node in walk(schema.schema()) for _ in node.get("properties", {})]) > 50


def test_every_object_is_closed() -> None:
    """additionalProperties is false or a schema on every object, so typos are errors."""
    objects = [(path, node) for path, node in walk(schema.schema())
               if node.get("type") == "object"]
    assert len(objects) >= 15
    open_ = [path for path, node in objects
             if not (node.get("additionalProperties") is False
                     or isinstance(node.get("additionalProperties"), dict))]
    assert open_ == []


def test_every_default_is_valid_for_its_property() -> None:
    defaults = [(path, node) for path, node in walk(schema.schema()) if "default" in node]
    assert len(defaults) >= 30
    for path, node in defaults:
        sub = {k: v for k, v in node.items() if k != "default"}
        assert list(jsonschema.Draft202012Validator(sub).iter_errors(node["default"])) == [], path


def test_defaults_of_a_minimal_description() -> None:
    assert schema.with_defaults(MINIMAL) == {
        "schema_version": 1,
        "name": "mini",
        "description": "",
        "urdf": {"file": "mini.urdf", "args": {}, "packages": {}, "base_link": "base_link"},
        "ros": {"distro": "jazzy", "controller_name": "omni_controller", "update_rate": 500,
                "messages": {"package": "pi3hat_moteus_int_msgs"}},
        "hardware": {"profile": "pi3hat", "system_name": "Pi3Hat", "pi3hat": {},
                     "mock": {"calculate_dynamics": False, "disable_commands": False},
                     "custom": {"parameters": {}}, "sim_gains": {"kp": 50.0, "kd": 1.0},
                     "motors": {}, "distributors": {}},
        "wheels": {"drive": "none", "twist_limits": {"x": 0.5, "y": 0.5, "z": 1.0},
                   "saturation": "scale_twist", "saturation_margin": 0,
                   "geometry_tolerance": 0.001,
                       "angle_tolerance": 0.5},
        "joints": [],
        "second_encoder_joints": [],
        "distributors": [],
        "postures": {},
        "command": {"input_frequency": 100, "best_effort_qos": True, "deadline_qos": True,
                    "deadline_misses_to_inactive": 10, "joints_reference_timeout": 0.5,
                    "wheels_reference_timeout": 0.5, "twist_stamped": False,
                    "on_stream_loss": "inactive", "chainable": False},
        "safety": {"enabled": True, "temp_warning_threshold": 50.0,
                   "temp_critical_threshold": 57.0, "temp_recovery_hysteresis": 5.0,
                   "battery_min_voltage": 24.0, "volt_recovery_hysteresis": 1.0,
                   "ema_window_samples": 5000, "critical_strategy": "damping",
                   "damping_duration": 3.0, "heartbeat_timeout": 1.0,
                   "heartbeat_topic": "/nuc_heartbeat", "default_config": {}},
        "publish": {"odometry": False, "performance": True,
                    "rates": {k: 0 for k in ("joints_state", "joints_command", "performance",
                                             "distributors", "safety_state", "ill_conditioned",
                                             "odom", "limited_twist", "saturation_scale")}},
        "odometry": {"source": "position", "wheel_rate_noise": 0.05, "odom_frame_id": "odom",
                     "base_frame_id": "", "tf_frame_prefix": "", "enable_odom_tf": True,
                     "publish_rate": 0.0},
    }
    assert MINIMAL == {"schema_version": 1, "name": "mini", "urdf": {"file": "mini.urdf"}}
    jsonschema.Draft202012Validator(schema.schema()).validate(schema.with_defaults(MINIMAL))


def test_defaults_keep_given_values_and_fill_beside_them() -> None:
    data = {**MINIMAL, "ros": {"distro": "humble", "messages": {}},
            "hardware": {"sim_gains": {"kp": 5.0}},
            "postures": {"p": {"duration": 1.0, "joints": {"j": 0.5}}}}
    full = schema.with_defaults(data)
    assert full["ros"] == {"distro": "humble", "controller_name": "omni_controller",
                           "update_rate": 500, "messages": {"package": "pi3hat_moteus_int_msgs"}}
    assert full["hardware"]["sim_gains"] == {"kp": 5.0, "kd": 1.0}
    assert full["postures"] == {"p": {"duration": 1.0, "joints": {"j": 0.5}, "waypoints": [],
                                      "end_kp_scale": 1.0, "end_kd_scale": 1.0,
                                      "profile": "cosine", "lock_wheels": False}}


def test_defaults_share_nothing_with_the_description_or_the_schema() -> None:
    examples = sorted((ROOT / "robots").glob("*/robot.yaml"))
    assert examples
    for path in examples:
        doc, problems = parse_yaml(path.read_bytes(), path)
        assert problems == []
        full = schema.with_defaults(doc.data)
        mutable = {id(v) for v in _containers(doc.data)} | \
            {id(v) for v in _containers(schema.schema())}
        assert not mutable & {id(v) for v in _containers(full)}, path
        before = json.dumps(doc.data, sort_keys=True)
        full["hardware"]["added"] = {}  # changing the copy changes neither
        assert json.dumps(doc.data, sort_keys=True) == before


def _containers(value: Any) -> Iterator[Any]:
    if isinstance(value, dict | list):
        yield value
        for item in value.values() if isinstance(value, dict) else value:
            yield from _containers(item)


def validate(text: str) -> list[str]:
    doc, problems = parse_yaml(text.encode(), Path("robot.yaml"))
    assert problems == []
    return [f"{d.mark.line}:{d.mark.column} {d.path}: {d.message}" for d in schema.validate(doc)]


def test_minimal_description_is_valid() -> None:
    assert validate("schema_version: 1\nname: mini\nurdf: {file: mini.urdf}\n") == []


@pytest.mark.parametrize(("text", "expected"), [
    # a wrong type is reported once, not again as a bound violation
    ("ros: {update_rate: 0.5}",
     ["4:20 ros.update_rate: expected an integer, got a number 0.5"]),
    # below a key that does not apply, its own problems are not reported
    ("wheels: {drive: differential, joints: {LEFT: [a], RIGHT: [b]}, driveshaft: {x: 1}}",
     ["4:64 wheels.driveshaft: 'driveshaft' does not apply when wheels.drive is "
      "'differential'; remove it"]),
    # an unknown drive: which keys apply is unknown
    ("wheels: {drive: mecanum_, radius: 0.05}",
     ["4:17 wheels.drive: \"mecanum_\" is not one of \"mecanum\", \"differential\", "
      "\"omni\", \"rollers\", \"none\"; did you mean 'mecanum'?"]),
    # an abbreviation is suggested like a typo
    ("hardware: {interfaces: simulation}",
     ["4:24 hardware.interfaces: \"simulation\" is not one of \"pi3hat\", \"sim\"; "
      "did you mean 'sim'?"]),
    # a retired key says how to rewrite it
    ("hardware: {mode: sim}",
     ["4:12 hardware.mode: hardware.mode was replaced by hardware.profile: write `profile: "
      "pi3hat` for `mode: hardware` (and fill hardware.motors), `profile: gazebo` for `mode: "
      "sim` (or `profile: mock` with `interfaces: sim`)"]),
    # bad key names are reported at the key, with the key in the path
    ("urdf: {file: a.urdf, args: {2x: y}}",
     ["4:29 urdf.args.2x: '2x' is not allowed as a key here; must be an identifier "
      "(letters, digits, underscores)"]),
    ("publish: yes", ["4:10 publish: expected a mapping, got true"]),
    ("joints: [a, b, a]", ["4:16 joints[2]: 'a' is listed more than once; remove the repetition"]),
    ("distributors: [\"\"]", ["4:16 distributors[0]: must not be empty"]),
])
def test_error_translation(text: str, expected: list[str]) -> None:
    head = "schema_version: 1\nname: mini\nurdf: {file: mini.urdf}\n"
    if text.startswith("urdf:"):
        head = "schema_version: 1\nname: mini\n\n"
    assert validate(head + text + "\n") == expected


def test_not_a_mapping() -> None:
    doc, _ = parse_yaml(b"", Path("robot.yaml"))
    [d] = schema.validate(doc)
    assert d.message.startswith("the description must be a mapping of keys (schema_version, "
                                "name, urdf, ...), got an empty file")
