"""Fixtures of the generation tests: the example robots described and rendered once."""

from __future__ import annotations

import pytest
from generation_support import CPP_REPORT, CPP_WALL, ROBOTS

from generator.base.diagnostics import Severity
from generator.pipeline import Described, describe, discover
from generator.render.assemble import outputs
from generator.render.output import OutputSet


@pytest.fixture(scope="session")
def described() -> dict[str, Described]:
    """Every robots/*/robot.yaml through the pipeline, by directory name."""
    return {path.parent.name: describe(path) for path in discover(ROBOTS)}


@pytest.fixture(scope="session")
def rendered(described: dict[str, Described]) -> dict[str, OutputSet]:
    """The in-memory output of every example robot and message package, by folder."""
    problems = [d.format() for r in described.values() for d in r.diagnostics
                if d.severity is not Severity.INFO]
    valid = [(r.robot, r.kinematics) for r in described.values()
             if r.ok and r.robot is not None and r.kinematics is not None]
    if len(valid) != len(described):
        pytest.fail("an example robot is invalid:\n" + "\n".join(problems), pytrace=False)
    return {s.folder: s for s in outputs(valid)}


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    if not CPP_REPORT:
        return
    tr = terminalreporter
    tr.section("generated C++ core tests (GoogleTest)")
    for robot, variants in sorted(CPP_REPORT.items()):
        parts = [f"{variant}: {tests} tests, build {build:.1f} s, run {run:.2f} s"
                 for variant, (tests, build, run) in sorted(variants.items())]
        tr.write_line(f"{robot:<12} " + "; ".join(parts))
    if "builds" in CPP_WALL:
        tr.write_line(f"all configure + build steps: {CPP_WALL['builds']:.1f} s wall clock "
                      f"({CPP_WALL['jobs']:.0f} builds, {CPP_WALL['workers']:.0f} at a time)")
