"""Seeded mutation fuzzing of the example URDF/xacro files.

Each mutant is a copy of one robots/<robot>/ with one mistake in one of its URDF/xacro files:
a number replaced by one no URDF may hold (NaN, infinity, 1e308, two numbers, non-ASCII
digits, a word, a non-positive size), a wheel joint's type changed, a link renamed, a
`<limit>` removed, or a random text edit (a line deleted or duplicated, the file truncated,
garbage inserted). Deleting `<origin>`/`<axis>` lines is left out: the result is a different,
valid robot, which no tool can tell from the intended one.

The contract for every mutant, run through the CLI (`validate`):

* exit 0 or 1, no traceback, no hang, nothing written to file descriptor 2 by a library
  (urdfdom) and no Python warning: every stderr line is a diagnostic `file:line:col: ...`
  at a line that exists in that file;
* exit 1 comes with an error located in a URDF/xacro file (the mutated one, another one of
  the robot, or the kept xacro expansion); or in robot.yaml where the description uses what
  the URDF now lacks (a wheel joint that became fixed, a joint without its effort limit: the
  message names the URDF); or a xacro failure at robot.yaml's `urdf.file` when xacro itself
  cannot say where (e.g. a property used in an expression elsewhere);
* exit 0 leaves the kinematics unchanged: the URDF joints and the wheel IK equal the
  pristine robot's.

MULINEX_URDF_FUZZ_MUTANTS (per robot, default 10) fuzzes longer locally.
"""

from __future__ import annotations

import os
import random
import re
import shutil
from collections.abc import Callable, Iterator
from functools import cache
from pathlib import Path

import pytest
from secutil import DIAGNOSTIC, ROBOTS, ROOT, run_cli, stderr_problems

from generator.pipeline import describe
from generator.source.urdf import captured_stderr_fd

MUTANTS = int(os.environ.get("MULINEX_URDF_FUZZ_MUTANTS", "10"))
SEED = 19
TIMEOUT = 20.0
BAD_NUMBERS = ("nan", "-inf", "inf", "NaN", "1e308", "-1e308", "1 2", "\u0661", "abc", "1e6",
               "0x10", "1,5")
SIZE_ATTRIBUTES = ("radius", "length", "size")
NUMBER = re.compile(r"""(?<![\w:.-])([a-z_]+)\s*=\s*"(-?[0-9.]+(?:e-?[0-9]+)?(?: +-?[0-9.]+"""
                    r"""(?:e-?[0-9]+)?)*)\"""")

Mutation = Callable[[random.Random, str], str | None]


def _bad_number(rng: random.Random, text: str) -> str | None:
    found = list(NUMBER.finditer(text))
    if not found:
        return None
    m = rng.choice(found)
    numbers = m.group(2).split()
    numbers[rng.randrange(len(numbers))] = rng.choice(BAD_NUMBERS)
    return text[: m.start(2)] + " ".join(numbers) + text[m.end(2):]


def _bad_size(rng: random.Random, text: str) -> str | None:
    found = [m for m in NUMBER.finditer(text) if m.group(1) in SIZE_ATTRIBUTES]
    if not found:
        return None
    m = rng.choice(found)
    return text[: m.start(2)] + rng.choice(("0", "-0.05", "-1 -1 -1")) + text[m.end(2):]


def _joint_type(rng: random.Random, text: str) -> str | None:
    found = list(re.finditer(r'type="continuous"', text))
    if not found:
        return None
    m = rng.choice(found)
    kind = rng.choice(("revolute", "fixed", "prismatic", "floating", "planar", "contnuous"))
    return text[: m.start()] + f'type="{kind}"' + text[m.end():]


def _rename_link(rng: random.Random, text: str) -> str | None:
    found = list(re.finditer(r'<link name="([^"$]+)"', text))
    if not found:
        return None
    m = rng.choice(found)
    return text[: m.start(1)] + m.group(1) + "_renamed" + text[m.end(1):]


def _drop_limit(rng: random.Random, text: str) -> str | None:
    found = list(re.finditer(r"<limit\b[^>]*/>", text))
    if not found:
        return None
    m = rng.choice(found)
    return text[: m.start()] + text[m.end():]


def _lines(text: str) -> list[str]:
    return text.splitlines(keepends=True)


def _delete_line(rng: random.Random, text: str) -> str | None:
    lines = _lines(text)
    candidates = [i for i, line in enumerate(lines) if line.strip()
                  and not re.search(r"<(origin|axis)\b", line)]
    if not candidates:
        return None
    del lines[rng.choice(candidates)]
    return "".join(lines)


def _duplicate_line(rng: random.Random, text: str) -> str | None:
    lines = _lines(text)
    i = rng.randrange(len(lines))
    lines.insert(i, lines[i])
    return "".join(lines)


def _truncate(rng: random.Random, text: str) -> str | None:
    return text[: rng.randrange(len(text) // 4, len(text))]


def _garbage(rng: random.Random, text: str) -> str | None:
    at = rng.randrange(len(text))
    junk = rng.choice(("<", ">", "&", '"', "\0", "</robot>", "<link>", "\u202e", "${",
                       "\ufffd\ufffd"))
    return text[:at] + junk + text[at:]


MUTATIONS: tuple[Mutation, ...] = (_bad_number, _bad_number, _bad_size, _joint_type,
                                   _rename_link, _drop_limit, _delete_line, _duplicate_line,
                                   _truncate, _garbage)


def urdf_files(robot_dir: Path) -> list[Path]:
    return sorted(p for p in (robot_dir / "urdf").rglob("*") if p.suffix in (".xacro", ".urdf"))


@cache
def pristine(robot: str) -> tuple[object, object]:
    return _kinematics(ROOT / "robots" / robot)


def _kinematics(robot_dir: Path) -> tuple[object, object]:
    """What a valid mutant must not change: the joint tree (limits aside) and the wheel IK."""
    result = describe(robot_dir)
    assert result.robot is not None and result.kinematics is not None
    tree = {j.name: (j.type, j.parent, j.child, j.axis, j.xyz, j.rpy, j.mimic)
            for j in result.robot.facts.joints.values()}
    return tree, result.kinematics.ik


def _line_count(file: Path) -> int:
    return len(file.read_bytes().splitlines()) or 1


def contract(robot: str, robot_dir: Path, mutated: Path) -> list[str]:
    """The contract's violations for one mutant (empty when it holds)."""
    with captured_stderr_fd() as raw:  # what C/C++ code (urdfdom) writes past Python
        run = run_cli(["validate", str(robot_dir)], timeout=TIMEOUT)
    problems = [f"crash: {run.crash}"] if run.crash else []
    if raw:
        problems.append(f"raw output on fd 2: {raw[:5]!r}")
    if run.code not in (0, 1):
        problems.append(f"exit {run.code}")
    problems += stderr_problems(run.stderr)
    located = False
    for line in run.stderr.splitlines():
        m = DIAGNOSTIC.match(line)
        if m is None:
            continue
        file = Path(m["file"])
        file = file if file.is_absolute() else Path.cwd() / file
        if not file.is_file() or int(m["line"]) > _line_count(file):
            problems.append(f"no such line: {line[:300]!r}")
        is_warning = line[m.end():].split(": ", 1)[-1].startswith(("warning: ", "info: "))
        in_urdf = file.suffix in (".xacro", ".urdf")
        xacro_failure = file.name == "robot.yaml" and "urdf.file: cannot load" in line \
            and "xacro failed" in line
        about_urdf = file.name == "robot.yaml" and "URDF" in line
        located = located or (not is_warning and (in_urdf or xacro_failure or about_urdf))
    if run.code == 1 and not located:
        problems.append(f"exit 1 without an error in a URDF/xacro file:\n{run.stderr[:600]}")
    if run.code == 0 and _kinematics(robot_dir) != pristine(robot):
        problems.append("accepted with changed kinematics")
    if problems:
        problems.insert(0, f"{robot}: {mutated.relative_to(robot_dir)}")
    return problems


def mutants(robot: str, count: int, seed: int) -> Iterator[tuple[str, Mutation, int]]:
    rng = random.Random(f"{seed}-{robot}")
    files = [p.relative_to(ROOT / "robots" / robot).as_posix()
             for p in urdf_files(ROOT / "robots" / robot)]
    for i in range(count):
        yield rng.choice(files), MUTATIONS[i % len(MUTATIONS)], rng.randrange(2**32)


@pytest.mark.parametrize("robot", ROBOTS)
def test_urdf_mutants_are_refused_with_a_location_or_keep_the_kinematics(
        robot: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MULINEX_GEN_CACHE", str(tmp_path / "cache"))
    monkeypatch.chdir(tmp_path)
    failures: list[str] = []
    for n, (rel, mutation, seed) in enumerate(mutants(robot, MUTANTS, SEED)):
        robot_dir = tmp_path / f"{robot}_{n}"
        shutil.copytree(ROOT / "robots" / robot, robot_dir)
        target = robot_dir / rel
        text = target.read_text(encoding="utf-8")
        mutated = mutation(random.Random(seed), text)
        if mutated is None or mutated == text:
            continue
        target.write_text(mutated, encoding="utf-8")
        found = contract(robot, robot_dir, target)
        if found:
            failures.append("\n  ".join([*found, f"mutation {mutation.__name__} seed {seed}"]))
        shutil.rmtree(robot_dir)
    assert not failures, "\n".join(failures)
