"""output.json_pretty writes exactly what json.dumps(indent=2, sort_keys=True) writes (the
manifest's bytes: a check compares them with the file before taking a folder from disk)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from generator.render import output

GENERATED = Path(__file__).resolve().parents[2] / "generated"
VALUES: list[object] = [
    {}, [], "", 0, -1.5, 1e300, True, False, None, "é ü \u2028 \x00 \" \\ / \t",
    {"b": 1, "a": [1, [2, []], {}], "c": {"d": {"e": "f"}}},
    [{"x": None}, [], [[]], {"": ""}],
    ("a", "b"),
    {"z": {1: "one", 2: "two"}},  # keys json itself converts to strings
]


@pytest.mark.parametrize("value", VALUES, ids=range(len(VALUES)))
def test_json_pretty_is_json_dumps(value: object) -> None:
    assert output.json_pretty(value) == json.dumps(value, indent=2, sort_keys=True)


def test_every_committed_manifest_is_what_manifest_bytes_writes() -> None:
    manifests = sorted(GENERATED.glob(f"*/{output.MANIFEST}"))
    assert manifests
    for path in manifests:
        data = json.loads(path.read_text(encoding="utf-8"))
        assert output.manifest_bytes(data["files"], data.get("inputs")) == path.read_bytes()
        assert output.json_pretty(data) == json.dumps(data, indent=2, sort_keys=True)
