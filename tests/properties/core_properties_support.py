"""Shared state of the core property tests: timings and counts for the terminal summary."""

from __future__ import annotations

# section -> lines, printed by conftest.py at the end of the session
REPORT: dict[str, list[str]] = {}


def note(section: str, line: str) -> None:
    REPORT.setdefault(section, []).append(line)
