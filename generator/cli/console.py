"""How the CLI talks: short aligned summaries on stdout, diagnostics grouped per file on
stderr, colour only on a terminal (and never with NO_COLOR), --quiet and --verbose.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TextIO

from generator.base.diagnostics import Diagnostic, Severity, sort_key

_CODES = {"red": "31", "yellow": "33", "green": "32", "bold": "1", "dim": "2", "cyan": "36"}


def _wants_color(stream: TextIO, mode: str) -> bool:
    if mode == "always":
        return True
    if mode == "never" or os.environ.get("NO_COLOR"):
        return False
    return hasattr(stream, "isatty") and stream.isatty()


@dataclass
class Console:
    quiet: bool = False
    verbose: bool = False
    color: str = "auto"  # auto | always | never

    def _paint(self, text: str, style: str, stream: TextIO) -> str:
        if not _wants_color(stream, self.color):
            return text
        return f"\033[{_CODES[style]}m{text}\033[0m"

    def say(self, text: str) -> None:
        """A normal result line (stdout); silenced by --quiet."""
        if not self.quiet:
            print(text, file=sys.stdout)

    def detail(self, text: str) -> None:
        """Only with --verbose."""
        if self.verbose and not self.quiet:
            print(text, file=sys.stdout)

    def ok(self, text: str) -> None:
        """`ok: <text>` with ok in green."""
        self.say(f"{self._paint('ok', 'green', sys.stdout)}: {text}")

    def problem(self, text: str) -> None:
        """A one-line problem that is not a diagnostic (stderr, never silenced)."""
        print(self._paint(text, "bold", sys.stderr), file=sys.stderr)

    def table(self, rows: Sequence[Sequence[str]]) -> None:
        """Left-aligned columns."""
        if self.quiet or not rows:
            return
        widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
        for row in rows:
            print("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())

    def diagnostics(self, items: Iterable[Diagnostic], show_info: bool = False) -> None:
        """Grouped per file, in line order; infos only when asked (or --verbose). Every line
        stays a plain `file:line:col: path: message` (editors and CI parse them)."""
        shown = [d for d in sorted(items, key=sort_key)
                 if d.severity is not Severity.INFO or show_info or self.verbose]
        for d in shown:  # sorted by file, then line: each file's problems stay together
            print(self._format(d), file=sys.stderr)

    def _format(self, d: Diagnostic) -> str:
        text = d.format()
        if not _wants_color(sys.stderr, self.color):
            return text
        where, _, rest = text.partition(": ")
        style = {"error": "red", "warning": "yellow", "info": "cyan"}[d.severity.value]
        return f"{self._paint(where, 'bold', sys.stderr)}: {self._paint(rest, style, sys.stderr)}"
