"""Where the tool's data lives: next to the package when installed from a wheel
(generator/templates, generator/schemas), at the repository top level when editable."""

from __future__ import annotations

from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]  # generator/


def resource(name: str) -> Path:
    """`templates` or `schemas`: the installed copy if present, else the repository's."""
    for base in (PACKAGE, PACKAGE.parent):
        candidate = base / name
        if candidate.exists():
            return candidate
    raise FileNotFoundError(f"mulinex-gen data directory {name!r} is missing from the install")


def cache_dir(kind: str) -> Path | None:
    """A per-user cache directory ($MULINEX_GEN_CACHE or $XDG_CACHE_HOME/mulinex-gen), or None
    when it cannot be created (the tool then simply works without the cache)."""
    import os

    root = os.environ.get("MULINEX_GEN_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "mulinex-gen")
    path = Path(root) / kind
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return path
