"""README.md stays true: its format reference is the schema's, its example is a real robot."""

from __future__ import annotations

from pathlib import Path

from generator.source import schema, schema_doc

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text(encoding="utf-8")


def test_format_reference_is_generated_from_the_schema() -> None:
    start = README.index(schema_doc.BEGIN) + len(schema_doc.BEGIN) + 1
    end = README.index(schema_doc.END)
    assert README[start:end] == schema_doc.markdown(schema.schema()), \
        "README format reference drifted: paste `mulinex-gen schema --markdown` between the markers"


def test_every_schema_key_is_documented() -> None:
    reference = schema_doc.markdown(schema.schema())
    for key in ("wheels.nominal_posture", "wheels.geometry_tolerance",
                "postures.<name>.waypoints", "safety.critical_strategy",
                "command.deadline_misses_to_inactive", "hardware.sim_gains.kp"):
        assert f"`{key}`" in reference


def test_the_example_in_readme_is_the_omniquad_description() -> None:
    example = (REPO / "robots/omniquad/robot.yaml").read_text(encoding="utf-8")
    assert f"```yaml\n{example}```" in README


def test_quick_start_has_the_two_commands() -> None:
    quick = README[README.index("## Quick start"):README.index("## The description format")]
    assert "make generate" in quick and "make test" in quick
    assert "make test" in (REPO / ".ci/run").read_text(encoding="utf-8")
