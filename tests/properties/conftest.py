"""Terminal summary of the core property tests (counts and timings)."""

from __future__ import annotations

import pytest
from core_properties_support import REPORT


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    for section, lines in REPORT.items():
        terminalreporter.section(section)
        for line in lines:
            terminalreporter.write_line(line)
