"""The values found valid against a subschema, kept across descriptions (schema_verdicts):
a description validated with kept verdicts gets the diagnostics of one validated afresh, and
a changed value is validated again."""

from __future__ import annotations

from pathlib import Path

import pytest

from generator.base.diagnostics import Diagnostic
from generator.source import schema, schema_verdicts
from generator.source.load import parse_yaml

ROOT = Path(__file__).resolve().parents[2]
OMNICAR = (ROOT / "robots" / "omnicar" / "robot.yaml").read_text(encoding="utf-8")
FILE = ROOT / "robots" / "omnicar" / "robot.yaml"


def validate(text: str) -> list[Diagnostic]:
    doc, problems = parse_yaml(text.encode(), FILE)
    assert problems == []
    return schema.validate(doc)


def fresh(text: str) -> list[Diagnostic]:
    schema_verdicts._KEPT.clear()
    return validate(text)


@pytest.fixture(autouse=True)
def forget() -> None:
    schema_verdicts._KEPT.clear()


def test_the_robot_schema_keeps_verdicts() -> None:
    assert schema_verdicts.applies(schema.schema())
    assert validate(OMNICAR) == []
    assert len(schema_verdicts._KEPT) > 10  # the sections, and the values inside them


@pytest.mark.parametrize(("old", "new", "path"), [
    ("radius: 0.05", "radius: -0.05", "wheels.radius"),
    ("kp: 20.0", "kp: fast", "hardware.motor_defaults.kp"),
    ("{id: 1, bus: 3}", "{id: 1, bus: 3, speed: 2}", "hardware.motors.LF_WHEEL_JNT.speed"),
    ("schema_version: 1", "schema_version: true", "schema_version"),  # true is not 1
    ("schema_version: 1", "schema_version: 1.0", None),  # JSON's 1.0 is 1
])
def test_a_changed_value_in_a_kept_section_is_validated(old: str, new: str,
                                                        path: str | None) -> None:
    assert validate(OMNICAR) == []
    changed = OMNICAR.replace(old, new, 1)
    assert changed != OMNICAR
    kept = validate(changed)
    assert kept == fresh(changed)
    assert [d.path for d in kept] == ([path] if path else [])


def test_a_kept_verdict_gives_the_diagnostics_of_a_fresh_one() -> None:
    bad = OMNICAR.replace("mecanum_angle: 135.0", "mecanum_angle: 500").replace(
        "name: omnicar", "name: Omni Car")
    assert validate(OMNICAR.replace("name: omnicar", "name: other")) == []
    kept = validate(bad)
    assert len(kept) == 2
    assert kept == fresh(bad)


def test_verdicts_stay_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(schema_verdicts._KEPT, "limit", 5)
    for k in range(4):
        assert validate(OMNICAR.replace("radius: 0.05", f"radius: 0.0{k + 1}")) == []
        assert len(schema_verdicts._KEPT) <= 5
    assert validate(OMNICAR.replace("radius: 0.05", "radius: 0")) == \
        fresh(OMNICAR.replace("radius: 0.05", "radius: 0"))


@pytest.mark.parametrize(("extra", "applies"), [
    ({}, True),
    ({"$defs": {"a": {"$id": "https://example.com/a", "type": "string"}}}, False),
    ({"$defs": {"a": {"$dynamicRef": "#node"}}}, False),
    ({"$dynamicAnchor": "node"}, False),
])
def test_verdicts_are_kept_only_where_a_subschema_has_one_meaning(extra: dict[str, object],
                                                                    applies: bool) -> None:
    base = {"$id": "https://example.com/robot", "properties": {"x": {"type": "string"}}}
    assert schema_verdicts.applies({**base, **extra}) is applies


def test_exact_keys_tell_types_and_order_apart() -> None:
    exact = schema_verdicts.exact
    assert len({exact(1), exact(1.0), exact(True)}) == 3
    assert exact({"a": 1, "b": [1, "x"]}) == exact({"a": 1, "b": [1, "x"]})
    assert exact({"a": 1, "b": 2}) != exact({"b": 2, "a": 1})
    assert exact([1]) != exact((1,))
