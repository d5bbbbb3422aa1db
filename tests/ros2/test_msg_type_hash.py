"""The generated message package is a drop-in for the robots' pi3hat_moteus_int_msgs: every
message has the RIHS01 type hash rosidl computes from the robots' definitions (so a node built
against either package talks to the other; comments do not enter the hash)."""

from __future__ import annotations

from pathlib import Path

import pytest
from ros2build import FIXTURE_MSG_PACKAGE, PI3HAT_REFERENCE_MSGS, type_hashes

pytestmark = pytest.mark.ros2

PACKAGE = "pi3hat_moteus_int_msgs"

def _hashes(definitions: dict[str, str], folder: Path, venv: Path) -> dict[str, str]:
    msg = folder / PACKAGE / "msg"
    msg.mkdir(parents=True)
    for name, text in definitions.items():
        (msg / f"{name}.msg").write_text(text, encoding="utf-8")
    return type_hashes(sorted(msg.glob("*.msg")), PACKAGE, venv=venv)


def test_generated_messages_have_the_robots_type_hashes(ros2_venv: Path, tmp_path: Path) -> None:
    generated = sorted((FIXTURE_MSG_PACKAGE / "msg").glob("*.msg"))
    assert [p.stem for p in generated] == sorted(PI3HAT_REFERENCE_MSGS)
    ours = type_hashes(generated, PACKAGE, venv=ros2_venv)
    reference = _hashes(PI3HAT_REFERENCE_MSGS, tmp_path, ros2_venv)
    assert set(reference) == set(PI3HAT_REFERENCE_MSGS)
    assert all(h.startswith("RIHS01_") and len(h) == 7 + 64 for h in reference.values())
    assert ours == reference


def test_the_hash_sees_field_order_and_type(ros2_venv: Path, tmp_path: Path) -> None:
    """What the comparison above can catch: two fields swapped, or a type widened."""
    base = "std_msgs/Header header\nfloat64 v_x\nfloat64 v_y\nfloat64 omega\n"
    variants = {"Base": base, "Swapped": base.replace("v_x\nfloat64 v_y", "v_y\nfloat64 v_x"),
                "Float32": base.replace("float64 omega", "float32 omega")}
    hashes = _hashes(variants, tmp_path, ros2_venv)
    assert len(set(hashes.values())) == 3
