"""README.md and docs/ stay true: the format reference is the schema's, the examples are real
robots, every doc page the README links exists, and the README stays a page one reads to the
end."""

from __future__ import annotations

import re
from pathlib import Path

from generator.source import schema, schema_doc

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text(encoding="utf-8")
FORMAT = (REPO / "docs" / "format.md").read_text(encoding="utf-8")


def test_format_reference_is_generated_from_the_schema() -> None:
    start = FORMAT.index(schema_doc.BEGIN) + len(schema_doc.BEGIN) + 1
    end = FORMAT.index(schema_doc.END)
    assert FORMAT[start:end] == schema_doc.markdown(schema.schema()), \
        "docs/format.md's reference drifted: paste `mulinex-gen schema --markdown` between the " \
        "markers"


def test_every_schema_key_is_documented() -> None:
    reference = schema_doc.markdown(schema.schema())
    for key in ("wheels.nominal_posture", "wheels.geometry_tolerance",
                "postures.<name>.waypoints", "safety.critical_strategy",
                "command.deadline_misses_to_inactive", "hardware.sim_gains.kp"):
        assert f"`{key}`" in reference


def test_the_examples_are_real_descriptions() -> None:
    omniquad = (REPO / "robots/omniquad/robot.yaml").read_text(encoding="utf-8")
    assert f"```yaml\n{omniquad}```" in FORMAT
    omnicar = (REPO / "robots/omnicar/robot.yaml").read_text(encoding="utf-8")
    assert f"```yaml\n{omnicar}```" in README


def test_every_linked_page_exists_and_the_readme_stays_short() -> None:
    for text, base in [(README, REPO), *((p.read_text(encoding="utf-8"), p.parent)
                                         for p in (REPO / "docs").glob("*.md"))]:
        for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", text):
            assert (base / target).exists(), target
    assert len(README.splitlines()) <= 200
    for page in ("format", "cli", "kinematics", "generated", "performance", "architecture"):
        assert f"(docs/{page}.md)" in README


def test_quick_start_has_the_two_commands() -> None:
    quick = README[README.index("## Quick start"):README.index("## A tour")]
    assert "make generate" in quick and "make test" in quick
    assert "make test" in (REPO / ".ci/run").read_text(encoding="utf-8")
