"""Where the tool's data lives: next to the package when installed from a wheel
(generator/templates, generator/schemas), at the repository top level when editable."""

from __future__ import annotations

import contextlib
import os
from functools import cache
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
    root = os.environ.get("MULINEX_GEN_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "mulinex-gen")
    path = Path(root) / kind
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return path


def make_room(directory: Path, limit: int) -> bool:
    """Keep a cache folder bounded: when it holds `limit` entries or more, its older half (by
    modification time) is removed. Call it once per process before adding entries (a
    concurrent reader of a removed entry recomputes it). False when the folder is unusable."""
    try:
        entries = list(os.scandir(directory))
        if len(entries) < limit:
            return True
        by_age = sorted(entries, key=lambda e: e.stat().st_mtime)
        for entry in by_age[:len(entries) - limit // 2]:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(entry.path)
    except OSError:
        return False
    return True


@cache
def room_made(directory: Path, limit: int) -> bool:
    """`make_room` once per process and folder, before a run's first new entry there: a run
    over a fleet adds one entry per robot and must not list the folder for each."""
    return make_room(directory, limit)
