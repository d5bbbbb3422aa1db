"""Where the tool's data lives: next to the package when installed from a wheel
(generator/templates, generator/schemas), at the repository top level when editable."""

from __future__ import annotations

from pathlib import Path

PACKAGE = Path(__file__).resolve().parent


def resource(name: str) -> Path:
    """`templates` or `schemas`: the installed copy if present, else the repository's."""
    for base in (PACKAGE, PACKAGE.parent):
        candidate = base / name
        if candidate.exists():
            return candidate
    raise FileNotFoundError(f"mulinex-gen data directory {name!r} is missing from the install")
