"""Where a URDF problem is shown: the user's URDF file, or for xacro the source line.

A plain URDF's problems are at their own line. A xacro file is expanded into text whose
lines exist nowhere, so the expansion is kept in a file the user can open (`kept`, named in
the message) and the problem is shown at the xacro source line it came from when that can
be determined: the owning element written literally (`<link name="LF_WHEEL"`) and, inside
it, the attribute (`radius="nan"`); an attribute written once in all sources counts too.
Otherwise the problem is shown at the line of the kept expansion.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from generator.base.diagnostics import Diagnostic, Mark, display_path
from generator.source.urdf_xml import UrdfProblem


@dataclass(frozen=True)
class UrdfSource:
    file: Path  # urdf.file
    kept: Path | None = None  # the kept xacro expansion (None for a plain URDF)
    xacro_files: tuple[Path, ...] = ()  # every file xacro read, urdf.file first

    def diagnostic(self, problem: UrdfProblem) -> Diagnostic:
        if self.kept is None and not self.xacro_files:
            return Diagnostic(self.file, problem.mark, problem.path, problem.message,
                              problem.severity)
        expanded = (f"line {problem.mark.line} of the xacro expansion "
                    f"{display_path(self.kept)}" if self.kept is not None else
                    f"line {problem.mark.line} of the xacro expansion of "
                    f"{display_path(self.file)}")
        found = _in_sources(self.xacro_files, problem)
        if found is not None:
            file, mark = found
            return Diagnostic(file, mark, problem.path, f"{problem.message} ({expanded})",
                              problem.severity)
        if self.kept is None:
            return Diagnostic(self.file, Mark(1, 1), problem.path,
                              f"{problem.message} ({expanded})", problem.severity)
        return Diagnostic(self.kept, problem.mark, problem.path, f"{problem.message} (in the "
                          f"xacro expansion of {display_path(self.file)}; the xacro line could "
                          "not be determined)", problem.severity)


@lru_cache(maxsize=64)
def _text(path: Path, mtime_ns: int) -> str:
    del mtime_ns  # part of the cache key
    try:
        return path.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return ""


def _read(path: Path) -> str:
    try:
        return _text(path, path.stat().st_mtime_ns)
    except OSError:
        return ""


def _mark(text: str, offset: int) -> Mark:
    line_start = text.rfind("\n", 0, offset) + 1
    return Mark(text.count("\n", 0, offset) + 1, offset - line_start + 1)


def _attribute(name: str, value: str, escape: bool = True) -> re.Pattern[str]:
    name = re.escape(name) if escape else name
    return re.compile(rf"(?<![\w:.-]){name}\s*=\s*([\"']){re.escape(value)}\1")


def _in_sources(files: tuple[Path, ...], problem: UrdfProblem) -> tuple[Path, Mark] | None:
    kind, _, name = problem.element.partition(" ")
    owner = re.compile(rf"<{re.escape(kind)}\b[^>]*\bname\s*=\s*([\"']){re.escape(name)}\1") \
        if kind else None
    attr = _attribute(*problem.attribute) if problem.attribute else None
    for file in files:
        text = _read(file)
        found = owner.search(text) if owner is not None else None
        if found is None:
            continue
        if attr is not None:
            end = text.find(f"</{kind}>", found.end())
            inside = attr.search(text, found.start(), end if end >= 0 else len(text))
            if inside is not None:
                return file, _mark(text, inside.start())
        return file, _mark(text, found.start())
    if problem.attribute is None:
        return None
    # Written once in all sources: the attribute itself, else its value (a xacro property
    # definition such as `value="nan"` that macros substitute).
    for pattern in (attr, _attribute(r"[\w:.-]+", problem.attribute[1], escape=False)):
        assert pattern is not None
        hits = [(file, m.start()) for file in files for m in pattern.finditer(_read(file))]
        if len(hits) == 1:
            return hits[0][0], _mark(_read(hits[0][0]), hits[0][1])
    return None
