"""Diagnostics: what is wrong, where (file:line:col + dotted path), and how to fix it.

Every user-facing problem in every stage is a Diagnostic; stages collect them and never
raise for user errors, so the CLI can print all of them at once.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


@dataclass(frozen=True, order=True)
class Mark:
    """A 1-based source position."""

    line: int
    column: int


@dataclass(frozen=True)
class Diagnostic:
    file: Path
    mark: Mark
    path: str
    message: str
    severity: Severity = Severity.ERROR

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def format(self, cwd: Path | None = None) -> str:
        where = f"{display_path(self.file, cwd)}:{self.mark.line}:{self.mark.column}"
        prefix = "" if self.is_error else f"{self.severity.value}: "
        path = f" {self.path}:" if self.path else ""
        return f"{where}:{path} {prefix}{self.message}"

    def to_json(self, cwd: Path | None = None) -> dict[str, object]:
        return {
            "severity": self.severity.value,
            "file": display_path(self.file, cwd),
            "line": self.mark.line,
            "column": self.mark.column,
            "path": self.path,
            "message": self.message,
        }


def display_path(path: Path, cwd: Path | None = None) -> str:
    """Relative to the working directory when below it (shorter, clickable), else absolute."""
    base = Path.cwd() if cwd is None else cwd
    try:
        return str(Path(os.path.abspath(path)).relative_to(base.resolve()))
    except ValueError:
        return str(path)


def has_errors(diagnostics: list[Diagnostic]) -> bool:
    return any(d.is_error for d in diagnostics)


def sort_key(d: Diagnostic) -> tuple[str, int, int, str]:
    return (str(d.file), d.mark.line, d.mark.column, d.path)
