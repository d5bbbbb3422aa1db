"""The invalid corpus: every tests/invalid/*.yaml is refused with exactly the diagnostics
its leading `# expect:` lines list, and never with a traceback.

An expectation line is `# expect: [FILE:]LINE:COL PATH: FRAGMENT` (PATH `-` for a diagnostic
of the whole file; FILE, relative to the case, for a diagnostic located in a URDF or xacro
file rather than the case itself): the tool must report an error at exactly that line and
column of that file with exactly that dotted path, and a message containing FRAGMENT. A FILE
belongs to the one case naming it, so its diagnostics are attributed to that case. The set
of error diagnostics must equal the expected set (same count); warnings are not compared.

The real command line (`python -m generator validate`) runs in a few subprocesses, each
validating a share of the cases: one process per case would cost an interpreter start and
the pinocchio import each time.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests" / "invalid"
CASES = sorted(CORPUS.glob("*.yaml"))
EXAMPLES = ("hexacar", "kiwi", "octocar", "omnicar", "omniquad", "quadruped", "skidsteer")

EXPECT = re.compile(r"^# expect: (?:(?P<file>[^\s:]+):)?(?P<line>\d+):(?P<col>\d+) (?P<path>\S+): "
                    r"(?P<fragment>.+)$")
DIAGNOSTIC = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<rest>.+)$")


@dataclass(frozen=True)
class Expected:
    file: str
    line: int
    col: int
    path: str
    fragment: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col} {self.path or '-'}: ...{self.fragment}..."


@dataclass(frozen=True)
class Reported:
    file: str
    line: int
    col: int
    path: str
    message: str
    severity: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col} {self.path or '-'}: {self.message}"


@dataclass(frozen=True)
class Run:
    returncode: int
    stdout: str
    stderr: str


def label(case: Path) -> str:
    """How the tool names the case file when run from the repository root."""
    return case.relative_to(ROOT).as_posix()


def expectations(case: Path) -> list[Expected]:
    found = []
    for line in case.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        if line.startswith("# expect:"):
            m = EXPECT.match(line)
            assert m, f"{case.name}: malformed expectation {line!r}"
            path = "" if m["path"] == "-" else m["path"]
            file = label(case) if m["file"] is None else \
                (case.parent / m["file"]).resolve().relative_to(ROOT).as_posix()
            found.append(Expected(file, int(m["line"]), int(m["col"]), path, m["fragment"]))
    return found


@cache
def owners() -> dict[str, Path]:
    """The case each reported file belongs to: its own, and the URDF files it expects."""
    out: dict[str, Path] = {}
    for case in CASES:
        for file in {label(case), *(e.file for e in expectations(case))}:
            assert out.setdefault(file, case) == case, f"{file} is expected by two cases"
    return out


def parse(line: str) -> tuple[str, Reported]:
    """`file:line:col: [path:] [warning: ]message` -> (file, diagnostic)."""
    m = DIAGNOSTIC.match(line)
    assert m, f"not a diagnostic: {line!r}"
    path, message = "", m["rest"]
    head, sep, tail = message.partition(": ")
    if sep and " " not in head:  # dotted paths never contain spaces; messages always do
        path, message = head, tail
    severity = "error"
    for level in ("warning", "info"):
        if message.startswith(f"{level}: "):
            severity, message = level, message.removeprefix(f"{level}: ")
    return m["file"], Reported(m["file"], int(m["line"]), int(m["col"]), path, message,
                               severity)


@cache
def runs() -> dict[Path, Run]:
    """The result of the process that validated each case (cases share processes)."""
    workers = max(1, min(4, os.cpu_count() or 1))
    shares = [CASES[i::workers] for i in range(workers)]
    procs = [
        (share, subprocess.Popen(
            [sys.executable, "-m", "generator", "validate", *(label(c) for c in share)],
            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        ))
        for share in shares if share
    ]
    out: dict[Path, Run] = {}
    for share, proc in procs:
        stdout, stderr = proc.communicate(timeout=120)
        for case in share:
            out[case] = Run(proc.returncode, stdout, stderr)
    return out


def reported(case: Path) -> list[Reported]:
    found = (parse(line)[1] for line in runs()[case].stderr.splitlines())
    return [d for d in found if owners().get(d.file) == case]


def test_corpus_is_complete() -> None:
    assert len(CASES) >= 30
    for robot in EXAMPLES:
        assert CORPUS / f"broken_{robot}.yaml" in CASES
    for case in CASES:
        assert expectations(case), f"{case.name} has no `# expect:` line"


def test_only_diagnostics_are_printed() -> None:
    """Nothing validates (stdout is empty) and every stderr line is a case's diagnostic."""
    labels = set(owners())
    for run in set(runs().values()):
        assert run.returncode == 1
        assert run.stdout == ""
        for line in run.stderr.splitlines():
            assert parse(line)[0] in labels, line


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_invalid_case(case: Path) -> None:
    run = runs()[case]
    assert "Traceback" not in run.stderr
    assert run.returncode == 1
    errors = [d for d in reported(case) if d.severity == "error"]
    expected = expectations(case)
    listing = "\n".join(f"  {d}" for d in errors)
    assert len(errors) == len(expected), f"{case.name} reported:\n{listing}"
    unmatched = list(errors)
    for want in expected:
        match = next((d for d in unmatched if (d.file, d.line, d.col, d.path) ==
                      (want.file, want.line, want.col, want.path) and want.fragment in d.message),
                     None)
        assert match is not None, f"{case.name}: no diagnostic {want}; reported:\n{listing}"
        unmatched.remove(match)
