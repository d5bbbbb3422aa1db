"""Options shared by the whole test suite."""

from __future__ import annotations

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-golden",
        action="store_true",
        default=False,
        help="tests/generation/test_golden.py: write the rendered files into generated/ "
        "(through generator.render.output.write) instead of failing on a difference",
    )
