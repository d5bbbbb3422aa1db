"""Stage 6 — output: the in-memory tree written atomically, with a manifest; and `check`.

Each generated folder under `--out` (one per robot, one per message package) carries a
manifest of the files the tool wrote there. A file is rewritten only when its bytes
change (colcon then rebuilds only what changed), always through a temporary file and a
rename (a reader or a crash never sees half a file). Files that an earlier run generated
and this run no longer produces are removed — only if they still hold what was generated.
Nothing outside the folder, and nothing the tool did not write, is ever touched.
"""

from __future__ import annotations

import contextlib
import difflib
import hashlib
import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from generator import __version__

MANIFEST = ".mulinex-gen-manifest.json"


class OutputError(Exception):
    """The output location is unsafe or unwritable (usage error)."""


@dataclass(frozen=True)
class OutputSet:
    folder: str  # one path component below --out
    files: dict[str, bytes]  # path below the folder -> content (manifest excluded)

    def with_manifest(self) -> dict[str, bytes]:
        manifest = {
            "generator": "mulinex-gen",
            "version": __version__,
            "files": {p: hashlib.sha256(c).hexdigest() for p, c in sorted(self.files.items())},
        }
        text = json.dumps(manifest, indent=2, sort_keys=True) + "\n"
        return {**self.files, MANIFEST: text.encode()}


@dataclass
class Report:
    written: list[str] = field(default_factory=list)
    unchanged: list[str] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)
    kept: list[str] = field(default_factory=list)  # obsolete but modified by hand: left alone


@dataclass(frozen=True)
class Difference:
    path: str  # relative to --out
    kind: str  # missing | changed | obsolete
    diff: str


def _safe_folder(out: Path, folder: str) -> Path:
    if not folder or folder in (".", "..") or "/" in folder or "\\" in folder:
        raise OutputError(f"unsafe output folder name {folder!r}")
    root = out.resolve()
    target = out / folder
    if target.is_symlink() or not target.resolve().is_relative_to(root):
        raise OutputError(f"{target} leads outside {out}; remove the link")
    return target


def _safe_file(folder: Path, rel: str) -> Path:
    parts = Path(rel).parts
    if Path(rel).is_absolute() or ".." in parts or not parts:
        raise OutputError(f"unsafe generated path {rel!r}")
    path = folder / rel
    probe = folder
    for part in parts[:-1]:
        probe = probe / part
        if probe.is_symlink():
            raise OutputError(f"{probe} is a symbolic link; mulinex-gen does not write "
                              "through links")
    return path


def read_manifest(folder: Path) -> dict[str, str]:
    """path -> sha256 of what the last run generated here ({} when absent or unreadable)."""
    try:
        data = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
        files = data.get("files", {}) if isinstance(data, dict) else {}
        return {str(k): str(v) for k, v in files.items()} if isinstance(files, dict) else {}
    except (OSError, ValueError):
        return {}


def _current(path: Path) -> bytes | None:
    try:
        return path.read_bytes() if path.is_file() and not path.is_symlink() else None
    except OSError:
        return None


def atomic_write(path: Path, content: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(content)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write(out: Path, sets: list[OutputSet]) -> Report:
    report = Report()
    for output in sets:
        folder = _safe_folder(out, output.folder)
        old = read_manifest(folder)
        files = output.with_manifest()
        manifest = files.pop(MANIFEST)
        for rel, content in sorted(files.items()):
            path = _safe_file(folder, rel)
            shown = f"{output.folder}/{rel}"
            if _current(path) == content:
                report.unchanged.append(shown)
            else:
                atomic_write(path, content)
                report.written.append(shown)
        _remove_obsolete(folder, output.folder, old, set(files), report)
        path = folder / MANIFEST
        if _current(path) != manifest:
            atomic_write(path, manifest)
    return report


def _remove_obsolete(folder: Path, name: str, old: dict[str, str], new: set[str],
                     report: Report) -> None:
    for rel in sorted(set(old) - new):
        try:
            path = _safe_file(folder, rel)
        except OutputError:
            continue  # a manifest entry that would escape the folder is never acted upon
        content = _current(path)
        if content is None:
            continue
        if hashlib.sha256(content).hexdigest() != old[rel]:
            report.kept.append(f"{name}/{rel}")
            continue
        path.unlink()
        report.removed.append(f"{name}/{rel}")
        parent = path.parent
        while parent != folder and not any(parent.iterdir()):
            parent.rmdir()
            parent = parent.parent


def check(out: Path, sets: list[OutputSet]) -> list[Difference]:
    """What `write` would change, as unified diffs (empty when up to date)."""
    found: list[Difference] = []
    for output in sets:
        folder = _safe_folder(out, output.folder)
        files = output.with_manifest()
        for rel, content in sorted(files.items()):
            path = _safe_file(folder, rel)
            current = _current(path)
            shown = f"{output.folder}/{rel}"
            if current is None:
                found.append(Difference(shown, "missing", f"missing: {shown}\n"))
            elif current != content:
                found.append(Difference(shown, "changed", _diff(shown, current, content)))
        old = read_manifest(folder)
        for rel in sorted(set(old) - set(files)):
            path = folder / rel
            if _current(path) is not None and hashlib.sha256(path.read_bytes()).hexdigest() \
                    == old[rel]:
                shown = f"{output.folder}/{rel}"
                found.append(Difference(shown, "obsolete", f"obsolete: {shown} "
                                        "(generated before, no longer produced)\n"))
    return found


def _diff(name: str, current: bytes, expected: bytes) -> str:
    try:
        a = current.decode("utf-8").splitlines(keepends=True)
        b = expected.decode("utf-8").splitlines(keepends=True)
    except UnicodeDecodeError:
        return f"binary file differs: {name}\n"
    lines = difflib.unified_diff(a, b, fromfile=f"{name} (on disk)",
                                 tofile=f"{name} (generated)")
    return "".join(line if line.endswith("\n") else line + "\n" for line in lines)
