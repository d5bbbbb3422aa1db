"""Mutation fuzzing of the example descriptions.

Each mutant starts from one of robots/*/robot.yaml (copied with its URDF into a temporary
directory) and gets structural mutations (keys deleted, duplicated, renamed; values of other
types, extreme numbers, hostile text, deep nesting) and/or text mutations (truncation, byte
flips, garbage, duplicate lines, tags, alias bombs, encodings, whole-file replacements).

The contract checked for every mutant:

* the CLI exits 0 or 1: no traceback, no usage error, no signal, no hang (5 s per run);
* every stderr line is a diagnostic `file:line:col: ...` of that robot.yaml (at a position
  inside it) or the one-line "nothing written" summary; exit 1 comes with an error;
* `generate` exits like `validate`, and when it exits 1 nothing below --out changed (the
  directory holds a previous good generation of every example; bytes and mtimes compared);
* no YAML tag is ever executed (the tag payloads would create a sentinel file).

`validate` runs for every mutant. `generate` runs for every mutant that `validate` refuses
(it stops before rendering, so it is cheap) and for every GENERATE_EVERY-th valid mutant
(rendering and clang-format cost ~0.15 s). The in-process run is the fast path; a seeded
batch of SUBPROCESS_MUTANTS runs `python -m generator generate` as real processes.

Reproducible: hypothesis runs derandomized with no example database; set
MULINEX_FUZZ_EXAMPLES to fuzz longer locally.
"""

from __future__ import annotations

import multiprocessing
import os
import shutil
import subprocess
import sys
import time
import traceback
import zlib
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from secutil import (
    DIAGNOSTIC,
    ROBOTS,
    ROOT,
    Entry,
    HypothesisDraw,
    Mutant,
    RandomDraw,
    copy_robot,
    hard_deadline,
    make_mutant,
    plain_locale,
    run_cli,
    snapshot,
    snapshot_diff,
    stderr_problems,
)

FUZZ_EXAMPLES = int(os.environ.get("MULINEX_FUZZ_EXAMPLES", "2000"))
SUBPROCESS_MUTANTS = 50
GENERATE_EVERY_VALID = 8
GENERATE_EVERY_INVALID = 2
TIMEOUT = 5.0


@dataclass
class Arena:
    base: Path
    robots: Path
    out: Path
    pristine: Path
    sentinel: Path
    state: dict[str, Entry] = field(default_factory=dict)
    stats: Counter[str] = field(default_factory=Counter)
    seconds: list[float] = field(default_factory=list)

    def restore(self) -> None:
        shutil.rmtree(self.out)
        shutil.copytree(self.pristine, self.out, symlinks=True)  # copy2: mtimes kept
        self.state = snapshot(self.out, contents=False)


def make_arena(base: Path) -> Arena:
    """Copies of the fuzzed examples and an --out holding a good generation of all of them."""
    base.mkdir(parents=True, exist_ok=True)
    robots = base / "robots"
    robots.mkdir()
    for robot in ROBOTS:
        copy_robot(robot, robots)
    out = base / "out"
    done = run_cli(["generate", "--out", str(out), *(str(robots / r) for r in ROBOTS)],
                   timeout=60)
    assert (done.code, done.crash) == (0, None), done.stderr
    pristine = base / "pristine"
    shutil.copytree(out, pristine, symlinks=True)
    a = Arena(base, robots, out, pristine, base / "tag-payload-was-executed")
    a.restore()
    return a


@pytest.fixture(scope="module")
def arena(tmp_path_factory: pytest.TempPathFactory) -> Arena:
    return make_arena(tmp_path_factory.mktemp("fuzz"))


def _show(m: Mutant) -> str:
    text = m.content[:1500]
    more = f" ... ({len(m.content)} bytes)" if len(m.content) > 1500 else ""
    return f"mutant of {m.robot} ({'+'.join(m.steps)}):\n{text!r}{more}"


def _has_error(stderr: str) -> bool:
    for line in stderr.splitlines():
        m = DIAGNOSTIC.match(line)
        if m and not line[m.end():].split(": ", 1)[-1].startswith(("warning:", "info:")):
            return True
    return False


def _selected(m: Mutant, every: int) -> bool:
    """An unbiased, reproducible 1-in-`every` choice (hypothesis prefers small numbers)."""
    return zlib.crc32(m.content) % every == 0


def check_mutant(a: Arena, m: Mutant) -> None:
    path = a.robots / m.robot / "robot.yaml"
    path.write_bytes(m.content)
    source = path.resolve()
    v = run_cli(["validate", str(path)], timeout=TIMEOUT)
    a.seconds.append(v.seconds)
    a.stats[f"validate exit {v.code}"] += 1
    assert v.crash is None, f"{v.crash}\n{_show(m)}"
    assert v.code in (0, 1), f"exit {v.code}\n{v.stderr}\n{_show(m)}"
    assert v.seconds < TIMEOUT, _show(m)
    problems = stderr_problems(v.stderr, source, m.content)
    assert not problems, f"{problems}\n{_show(m)}"
    if v.code == 1:
        assert _has_error(v.stderr), f"exit 1 without an error:\n{v.stderr}\n{_show(m)}"
    if not _selected(m, GENERATE_EVERY_INVALID if v.code else GENERATE_EVERY_VALID):
        return
    g = run_cli(["generate", "--out", str(a.out), str(path)], timeout=TIMEOUT)
    a.seconds.append(g.seconds)
    a.stats[f"generate exit {g.code}"] += 1
    assert g.crash is None, f"{g.crash}\n{_show(m)}"
    assert g.code == v.code, f"generate exit {g.code} != validate {v.code}\n{g.stderr}\n{_show(m)}"
    assert g.seconds < TIMEOUT, _show(m)
    assert not stderr_problems(g.stderr, source, m.content), f"{g.stderr}\n{_show(m)}"
    after = snapshot(a.out, contents=False)
    if g.code == 1:
        changes = snapshot_diff(a.state, after)
        assert not changes, f"exit 1 but --out changed: {changes[:10]}\n{_show(m)}"
    else:
        strays = [rel for rel in after if rel.endswith(".tmp")]
        assert not strays, strays
        a.restore()


@dataclass(frozen=True)
class HalfResult:
    seed: int
    tried: int
    runs: int
    seconds: float
    slowest: float
    stats: dict[str, int]
    failure: str | None


def fuzz_half(seed: int, examples: int, base: Path) -> HalfResult:
    """`examples` hypothesis mutants (@seed(seed), no database) against a fresh arena."""
    from hypothesis import reporting
    from hypothesis import seed as fixed_seed

    arena = make_arena(base)
    started = time.perf_counter()
    tried = [0]
    reported: list[str] = []

    @fixed_seed(seed)
    @settings(max_examples=examples, derandomize=False, database=None, deadline=None,
              suppress_health_check=list(HealthCheck), print_blob=True)
    @given(st.data())
    def fuzz(data: st.DataObject) -> None:
        draw = HypothesisDraw(data)
        mutant = make_mutant(draw, arena.sentinel)
        tried[0] += 1
        arena.stats[f"robot {mutant.robot}"] += 1
        arena.stats["+".join(mutant.steps)] += 1
        check_mutant(arena, mutant)
        assert not arena.sentinel.exists(), "a YAML tag was executed"

    failure = None
    def report(value: object) -> None:
        reported.append(str(value))

    with hard_deadline(900), plain_locale(), reporting.with_reporter(report):
        try:
            fuzz()
        except Exception as exc:  # hypothesis re-raises the (shrunk) failure
            # the falsifying example and the reproduce_failure blob are notes of the exception
            failure = "\n".join([*reported, *traceback.format_exception_only(exc)])
    if failure is None and snapshot(arena.out) != snapshot(arena.pristine):
        # Per mutant the tree is compared by (size, inode, mtime): every write of the tool
        # renames a new file into place. At the end the bytes too: still the pristine state.
        failure = "--out differs from the pristine generation at the end"
    return HalfResult(seed, tried[0], len(arena.seconds), time.perf_counter() - started,
                      max(arena.seconds, default=0.0), dict(arena.stats), failure)


@pytest.mark.slow
def test_fuzz_in_process(tmp_path: Path) -> None:
    """FUZZ_EXAMPLES mutants in two seeded halves: one in a spawned process, one here."""
    started = time.perf_counter()
    half = FUZZ_EXAMPLES // 2
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        other = pool.submit(fuzz_half, 2, FUZZ_EXAMPLES - half, tmp_path / "b")
        mine = fuzz_half(1, half, tmp_path / "a")
        results = [mine, other.result()]
    elapsed = time.perf_counter() - started
    for r in results:
        assert r.failure is None, f"seed {r.seed}:\n{r.failure}"
    tried = sum(r.tried for r in results)
    assert tried >= FUZZ_EXAMPLES, tried
    stats: Counter[str] = Counter()
    for r in results:
        stats.update(r.stats)
    print(f"\nfuzz: {tried} mutants, {sum(r.runs for r in results)} CLI runs in {elapsed:.1f} s "
          f"on 2 processes ({', '.join(f'{r.seconds:.1f} s' for r in results)}; slowest run "
          f"{max(r.slowest for r in results):.2f} s); {dict(sorted(stats.items()))}")


# --------------------------------------------------------------------------- real processes


def _subprocess_case(base: Path, pristine: Path, index: int, mutant: Mutant) -> str | None:
    """Run one mutant as `python -m generator generate`; a problem description or None."""
    work = base / f"case{index}"
    robot_dir = copy_robot(mutant.robot, work)
    path = robot_dir / "robot.yaml"
    path.write_bytes(mutant.content)
    out = work / "out"
    shutil.copytree(pristine, out, symlinks=True)
    before = snapshot(out)
    start = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, "-m", "generator", "generate", "--out", str(out),
                               str(path)], capture_output=True, cwd=ROOT, timeout=30,
                              env={**os.environ, "PYTHONUTF8": "1"}, check=False)
    except subprocess.TimeoutExpired:
        return f"case {index}: hung\n{_show(mutant)}"
    seconds = time.perf_counter() - start
    stderr = proc.stderr.decode("utf-8", "replace")
    if proc.returncode < 0:
        return f"case {index}: killed by signal {-proc.returncode}\n{_show(mutant)}"
    if proc.returncode not in (0, 1) or "Traceback" in stderr:
        return f"case {index}: exit {proc.returncode}\n{stderr[-3000:]}\n{_show(mutant)}"
    problems = stderr_problems(stderr, path.resolve(), mutant.content)
    if problems:
        return f"case {index}: {problems}\n{_show(mutant)}"
    if proc.returncode == 1:
        changes = snapshot_diff(before, snapshot(out))
        if changes:
            return f"case {index}: exit 1 but --out changed {changes[:5]}\n{_show(mutant)}"
    if seconds > 20:
        return f"case {index}: took {seconds:.1f} s"
    shutil.rmtree(work)
    return None


@pytest.mark.slow
def test_fuzz_as_subprocesses(arena: Arena) -> None:
    draw = RandomDraw(20240611)
    mutants = [make_mutant(draw, arena.sentinel) for _ in range(SUBPROCESS_MUTANTS)]
    base = arena.base / "subprocess"
    base.mkdir()
    started = time.perf_counter()
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda im: _subprocess_case(base, arena.pristine, *im),
                                enumerate(mutants)))
    problems = [r for r in results if r is not None]
    assert not problems, "\n\n".join(problems)
    assert not arena.sentinel.exists(), "a YAML tag was executed"
    print(f"\nfuzz: {len(mutants)} mutants as subprocesses in "
          f"{time.perf_counter() - started:.1f} s")
