"""Shared helpers of the security tests: the CLI run in-process under a watchdog, snapshots
of output trees, the stderr contract, and a seeded mutation engine for descriptions.

The mutation engine draws its choices through a small `Draw` interface so the same
mutations run under hypothesis (in-process fuzzing, shrinkable) and under a seeded
`random.Random` (the batch that runs as real subprocesses, in parallel).
"""

from __future__ import annotations

import contextlib
import copy
import faulthandler
import io
import math
import os
import random
import re
import shutil
import signal
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any, Protocol, TypeVar

import yaml

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = ("kiwi", "omnicar", "omniquad", "quadruped", "skidsteer")
ORIGINALS: dict[str, bytes] = {r: (ROOT / "robots" / r / "robot.yaml").read_bytes() for r in ROBOTS}

# file:line:col: — what every diagnostic line starts with.
DIAGNOSTIC = re.compile(r"^(?P<file>.+?):(?P<line>[0-9]+):(?P<col>[0-9]+): ")
# Non-diagnostic lines the CLI may print on stderr for a single description.
SUMMARY_LINES = ("mulinex-gen: nothing written (fix the errors above)",)

T = TypeVar("T")


# --------------------------------------------------------------------------- running the CLI


class MutantTimeout(BaseException):  # not an Exception: nothing in the tool may catch it
    """Raised by the watchdog inside a CLI run that takes too long."""


@dataclass(frozen=True)
class CliRun:
    code: int
    stdout: str
    stderr: str
    seconds: float
    crash: str | None = None  # the traceback of an exception that escaped main()


def _on_alarm(signum: int, frame: FrameType | None) -> None:
    raise MutantTimeout


def run_cli(argv: Sequence[str], timeout: float = 5.0) -> CliRun:
    """`generator.cli.main(argv)` in this process with stdout/stderr captured as bytes
    (strict UTF-8 for stdout, backslashreplace for stderr: what a real process does) and a
    SIGALRM watchdog for hangs in Python code (see `hard_deadline` for hangs in C code)."""
    from generator.cli import main as cli

    out = io.TextIOWrapper(io.BytesIO(), encoding="utf-8", errors="strict", newline="\n")
    err = io.TextIOWrapper(io.BytesIO(), encoding="utf-8", errors="backslashreplace",
                           newline="\n")
    crash: str | None = None
    code = -1
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    start = time.perf_counter()
    try:
        signal.setitimer(signal.ITIMER_REAL, timeout)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = cli.main(list(argv))
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else 2
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
                out.flush()
                err.flush()
    except MutantTimeout:
        crash = f"timeout: still running after {timeout} s"
    except BaseException:  # an escaped exception is the traceback a user would see
        crash = traceback.format_exc()
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    seconds = time.perf_counter() - start
    stdout = _decoded(out)
    stderr = _decoded(err)
    return CliRun(code, stdout, stderr, seconds, crash)


@contextlib.contextmanager
def hard_deadline(seconds: float) -> Iterator[None]:
    """The last resort for a hang in C code, where SIGALRM handlers cannot run: faulthandler
    prints every thread's stack and exits the test process after `seconds`."""
    faulthandler.dump_traceback_later(seconds, exit=True)
    try:
        yield
    finally:
        faulthandler.cancel_dump_traceback_later()


@contextlib.contextmanager
def plain_locale() -> Iterator[None]:
    """LANGUAGE=C while inside: argparse translates every help string through gettext, which
    looks for catalogues on disk per string for any other language (slow in a tight loop)."""
    saved = os.environ.get("LANGUAGE")
    os.environ["LANGUAGE"] = "C"
    try:
        yield
    finally:
        if saved is None:
            del os.environ["LANGUAGE"]
        else:
            os.environ["LANGUAGE"] = saved


def _decoded(stream: io.TextIOWrapper) -> str:
    buffer = stream.buffer
    assert isinstance(buffer, io.BytesIO)
    return buffer.getvalue().decode("utf-8")


def stderr_problems(stderr: str, source: Path | None = None,
                    text: bytes | None = None) -> list[str]:
    """Lines of `stderr` that break the contract: each line is a diagnostic
    `file:line:col: ...` (of `source`, at a position inside `text`) or a known summary."""
    bad = []
    lines = yaml_line_count(text) + 1 if text is not None else None
    for line in stderr.splitlines():
        if line in SUMMARY_LINES:
            continue
        m = DIAGNOSTIC.match(line)
        if m is None:
            bad.append(f"not a diagnostic: {line[:300]!r}")
            continue
        if source is not None and Path(os.path.abspath(m["file"])) != source:
            bad.append(f"diagnostic of another file: {line[:300]!r}")
        row, col = int(m["line"]), int(m["col"])
        if row < 1 or col < 1 or (lines is not None and row > lines):
            bad.append(f"position outside the file: {line[:300]!r}")
    return bad


YAML_BREAKS = re.compile("\r\n|[\r\n\x85\u2028\u2029]")


def yaml_line_count(raw: bytes) -> int:
    """Lines as YAML counts them (CR, LF, CRLF, NEL, LS and PS all break lines)."""
    return len(YAML_BREAKS.findall(raw.decode("utf-8", "replace"))) + 1


# --------------------------------------------------------------------------- output trees

# (kind, content / link target / (size, inode) when not read, mtime_ns)
Entry = tuple[str, bytes | str | tuple[int, int] | None, int]


def snapshot(root: Path, contents: bool = True) -> dict[str, Entry]:
    """Every entry below `root` (files: bytes, links: target, dirs), with its mtime_ns.
    Without `contents` a file is its (size, inode) instead of its bytes: the tool replaces
    files by renaming new ones over them, so any write changes the inode (and the mtime)."""
    found: dict[str, Entry] = {}
    if not root.exists():
        return found
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        base = Path(dirpath)
        for name in dirnames + filenames:
            path = base / name
            rel = path.relative_to(root).as_posix()
            st = path.lstat()
            if path.is_symlink():
                found[rel] = ("link", os.readlink(path), st.st_mtime_ns)
            elif path.is_dir():
                found[rel] = ("dir", None, st.st_mtime_ns)
            elif contents:
                found[rel] = ("file", path.read_bytes(), st.st_mtime_ns)
            else:
                found[rel] = ("file", (st.st_size, st.st_ino), st.st_mtime_ns)
    found["."] = ("dir", None, root.lstat().st_mtime_ns)
    return found


def snapshot_diff(before: dict[str, Entry], after: dict[str, Entry]) -> list[str]:
    changes = []
    for rel in sorted(set(before) | set(after)):
        a, b = before.get(rel), after.get(rel)
        if a is None:
            changes.append(f"created {rel}")
        elif b is None:
            changes.append(f"deleted {rel}")
        elif a[:2] != b[:2]:
            changes.append(f"changed {rel}")
        elif a[2] != b[2]:
            changes.append(f"touched {rel} (mtime)")
    return changes


def copy_robot(robot: str, dest: Path) -> Path:
    """A private copy of robots/<robot> (relative URDF paths keep working)."""
    target = dest / robot
    shutil.copytree(ROOT / "robots" / robot, target, symlinks=True)
    return target


# --------------------------------------------------------------------------- the draw interface


class Draw(Protocol):
    def integer(self, lo: int, hi: int) -> int: ...

    def pick(self, items: Sequence[T]) -> T: ...

    def chance(self, p: float) -> bool: ...

    def binary(self, max_size: int) -> bytes: ...


class RandomDraw:
    """Choices from a seeded random.Random (reproducible, no shrinking)."""

    def __init__(self, seed: int) -> None:
        self.rng = random.Random(seed)

    def integer(self, lo: int, hi: int) -> int:
        return self.rng.randint(lo, hi)

    def pick(self, items: Sequence[T]) -> T:
        return items[self.rng.randrange(len(items))]

    def chance(self, p: float) -> bool:
        return self.rng.random() < p

    def binary(self, max_size: int) -> bytes:
        return self.rng.randbytes(self.rng.randint(0, max_size))


class HypothesisDraw:
    """Choices drawn from hypothesis' `st.data()` (shrinkable)."""

    def __init__(self, data: Any) -> None:
        from hypothesis import strategies as st

        self.data = data
        self.st = st

    def integer(self, lo: int, hi: int) -> int:
        value: int = self.data.draw(self.st.integers(lo, hi))
        return value

    def pick(self, items: Sequence[T]) -> T:
        return items[self.integer(0, len(items) - 1)]

    def chance(self, p: float) -> bool:
        return self.integer(0, 999) < int(p * 1000)

    def binary(self, max_size: int) -> bytes:
        value: bytes = self.data.draw(self.st.binary(max_size=max_size))
        return value


# --------------------------------------------------------------------------- mutations


def sentinel_command(sentinel: Path) -> str:
    return f"touch {sentinel}"


def billion_laughs(levels: int = 9, width: int = 9) -> str:
    lines = ['a0: &a0 "lol"']
    for i in range(1, levels + 1):
        items = ", ".join(f"*a{i - 1}" for _ in range(width))
        lines.append(f"a{i}: &a{i} [{items}]")
    return "\n".join(lines) + "\n"


def _weird_scalars(d: Draw) -> Any:
    value = d.pick(_SCALARS)
    return "x" * d.integer(1000, 100_000) if value is _LONG else value


_LONG = object()
_SCALARS: list[Any] = [
        None, True, False, 0, 1, -1, -0.0, 0.5, 1e308, -1e308, 5e-324, 2**63, -(2**63) - 1,
        2**64, 10**400, -(10**400), math.nan, math.inf, -math.inf, "", " ", "0", "1.0",
        "true", "null", "~", "yes", "on", "NaN", ".inf", "1e400", _LONG,
        "\x00", "a\x00b", "\x1b[31mred", "\u202eevil\u202c", "\ufeffbom", "\ufffe", "\uffff",
        "é", "日本語", "😀", "\n", "a\nb", "a\r\nb", "\t", "\x85", "\u2028", "${7*7}",
        "$(find x)", "{{ 7*7 }}", "{% raw %}", "../../etc/passwd", "/etc/passwd", "..", ".",
        "a/b", "C:\\x", '"); system("rm -rf /"); //', "]]></name><evil/>", "*/ /*", "??/",
        "--", "'; DROP TABLE x; --", "%s%n%x", "LF_WHEEL_JNT", "base_link", "mecanum",
        "differential", "sim", "hardware", "humble", "pi3hat", "gazebo", "mock", "custom",
]


def weird_value(d: Draw, current: Any, depth: int = 0) -> Any:
    """A value of another type, an extreme number, hostile text, or a nested structure."""
    kind = d.integer(0, 9)
    if kind <= 4 or depth > 2:
        return _weird_scalars(d)
    if kind == 5:  # the same value in another type
        if isinstance(current, dict):
            return list(current.values()) if d.chance(0.5) else list(current)
        if isinstance(current, list):
            return current[0] if current and d.chance(0.5) else {str(i): v for i, v in
                                                                 enumerate(current)}
        return d.pick([[current], {"x": current}, str(current), None])
    if kind == 6:  # deep nesting
        value: Any = current
        for _ in range(d.integer(1, 80)):
            value = [value] if d.chance(0.5) else {"a": value}
        return value
    if kind == 7:  # many entries
        n = d.integer(0, 400)
        item = _weird_scalars(d)
        return [item if d.chance(0.3) else f"j{i}" for i in range(n)]
    if kind == 8:
        return {str(_weird_scalars(d))[:50]: weird_value(d, None, depth + 1)
                for _ in range(d.integer(0, 3))}
    return [weird_value(d, None, depth + 1) for _ in range(d.integer(0, 3))]


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, (*prefix, i))


def _parent(root: Any, path: tuple[Any, ...]) -> Any:
    node = root
    for part in path[:-1]:
        node = node[part]
    return node


KNOWN_KEYS = ("schema_version", "name", "description", "urdf", "file", "args", "packages",
              "base_link", "ros", "distro", "controller_name", "update_rate", "messages",
              "package", "hardware", "profile", "interfaces", "system_name", "pi3hat", "mock",
              "custom", "plugin", "parameters", "sim_gains", "motor_defaults", "motors", "id",
              "bus", "transmission", "limits", "max_effort", "second_encoder", "source",
              "resolutions",
              "kp", "kd", "wheels", "drive", "joints", "radius", "driveshaft", "x", "y", "z",
              "mecanum_angle", "track_width", "twist_limits", "nominal_posture",
              "geometry_tolerance", "twist_filter", "enabled", "cutoff_frequency",
              "second_encoder_joints", "distributors", "postures", "rest", "stand", "duration",
              "waypoints", "end_kp_scale", "end_kd_scale", "profile", "service", "lock_wheels",
              "command", "input_frequency", "best_effort_qos", "deadline_misses_to_inactive",
              "joints_reference_timeout", "wheels_reference_timeout", "safety",
              "temp_warning_threshold", "temp_critical_threshold", "critical_strategy",
              "damping_duration", "heartbeat_timeout", "default_config", "publish", "odometry",
              "performance", "LF", "LH", "RF", "RH", "LEFT", "RIGHT", "<<")


def _new_key(d: Draw, old: Any) -> Any:
    text = str(old)
    choice = d.integer(0, 6)
    if choice == 0 and len(text) > 1:  # a typo: drop a character
        i = d.integer(0, len(text) - 1)
        return text[:i] + text[i + 1:]
    if choice == 1:
        return text.upper() if d.chance(0.5) else text + "_"
    if choice == 2:
        return d.pick(KNOWN_KEYS)
    if choice == 3:
        return d.pick([1, True, None, 1.5, -0.0])  # non-string keys
    if choice == 4:
        return d.pick(["", " ", "a b", "x" * 10_000, "é", "\x00", "${x}", "a\nb", "..", "-"])
    return str(_weird_scalars(d))[:200]


def _nearby_number(d: Draw, x: float) -> Any:
    choice = d.integer(0, 7)
    try:
        return [-x, x * 1e6, x + 1e-9, 0, -0.0, x / 1e9, int(x), float(x) + 0.001][choice]
    except (OverflowError, ValueError):  # inf, nan or a huge int
        return x


def mutate_tree(d: Draw, data: Any) -> Any:
    """One structural mutation of plain YAML data (in place when possible)."""
    paths = list(_paths(data))
    path = d.pick(paths)
    op = d.integer(0, 9)
    if not path:
        return weird_value(d, data) if op < 3 else data
    parent = _parent(data, path)
    key = path[-1]
    current = parent[key]
    if op <= 1:  # delete
        del parent[key]
    elif op == 2 and isinstance(parent, dict):  # rename
        new = _new_key(d, key)
        parent[new] = parent.pop(key)
    elif op == 3 and isinstance(parent, list):  # duplicate an item (an alias if a container)
        parent.insert(int(key), current)
    elif op == 3 and isinstance(parent, dict):  # the same value under another key (aliases)
        parent[_new_key(d, key)] = current
    elif op in (4, 5, 6):  # replace by a weird value
        parent[key] = weird_value(d, current)
    elif op == 7 and isinstance(current, int | float) and not isinstance(current, bool):
        parent[key] = _nearby_number(d, current)
    elif op == 8:  # another valid-looking value of the same type (keeps mutants deep)
        if isinstance(current, bool):
            parent[key] = not current
        elif isinstance(current, str):
            parent[key] = d.pick([current + "x", current[:-1] or "x", current.upper(),
                                  current + " " + current, "Mulinex \u2014 " + current])
        elif isinstance(current, list) and current:
            parent[key] = list(reversed(current)) if d.chance(0.5) else current[:-1]
        else:
            parent[key] = weird_value(d, current)
    else:  # wrap in a list / mapping
        parent[key] = [current] if d.chance(0.5) else {"value": current}
    return data


def _dump(d: Draw, data: Any) -> bytes:
    try:
        text = yaml.dump(data, Dumper=_DUMPER, sort_keys=False, allow_unicode=d.chance(0.5),
                         default_flow_style=d.pick([False, None, True]),
                         width=d.pick([80, 10_000]))
    except (yaml.YAMLError, RecursionError, ValueError):
        text = "{}"
    return text.encode("utf-8", "surrogatepass")


NUMBER = re.compile(rb"(?<![\w.])-?[0-9]+(\.[0-9]+)?(?![\w.])")
NUMBERS = [b".nan", b".NaN", b".inf", b"-.inf", b"1e308", b"-1e308", b"1e400", b"-0.0",
           b"1" + b"0" * 400, b"-" + b"9" * 5000, b"0x1F", b"0o17", b"1_000", b"+.5", b"5e-324",
           b"!!float inf", b'!!float "inf\\n"', b'!!int "12"', b"!!binary aGk=", b"1:2:3",
           b"2001-12-14", b"~", b"0b101", b"1e", b"."]

TAGS = [b"!!python/object/apply:os.system [\"{cmd}\"]",
        b"!!python/object/new:os.system [\"{cmd}\"]",
        b"!!python/name:os.system", b"!!python/module:os",
        b"!<tag:yaml.org,2002:python/object/apply:os.system> [\"{cmd}\"]",
        b"!!set {a: null}", b"!!omap [a: 1]", b"!!pairs [a: 1]", b"!local x", b"!!binary aGk=",
        b"!!merge x", b"!!str 1", b"!!map {a: 1}", b"!!seq [1]", b"!!null ''", b"!!bool yes"]


def mutate_text(d: Draw, raw: bytes, cmd: bytes) -> bytes:
    """One text-level mutation of the YAML bytes."""
    # Alias bombs (op 9) cost ~0.2 s each: rare here, test_yaml_safety covers them in depth.
    op = d.pick([0, 1, 2, 3, 4, 5, 6, 7, 8, 10, 11, 12, 13] * 4 + [9])
    lines = raw.split(b"\n")
    if op == 0:  # truncate
        return raw[: d.integer(0, len(raw))]
    if op == 1:  # flip bytes
        buf = bytearray(raw)
        for _ in range(d.integer(1, 6)):
            if buf:
                i = d.integer(0, len(buf) - 1)
                buf[i] ^= 1 << d.integer(0, 7)
        return bytes(buf)
    if op == 2:  # insert garbage
        i = d.integer(0, len(raw))
        return raw[:i] + d.binary(64) + raw[i:]
    if op == 3:  # duplicate a line (duplicate keys)
        i = d.integer(0, len(lines) - 1)
        j = d.integer(0, len(lines))
        return b"\n".join([*lines[:j], lines[i], *lines[j:]])
    if op == 4:  # delete a line
        i = d.integer(0, len(lines) - 1)
        return b"\n".join(lines[:i] + lines[i + 1:])
    if op == 5:  # re-indent a line (spaces or a tab)
        i = d.integer(0, len(lines) - 1)
        lines[i] = d.pick([b"\t", b" ", b"  ", b"    "]) + lines[i]
        return b"\n".join(lines)
    if op == 6:  # replace a number
        found = list(NUMBER.finditer(raw))
        if found:
            m = d.pick(found)
            return raw[: m.start()] + d.pick(NUMBERS) + raw[m.end():]
        return raw
    if op == 7:  # a tag as the value of some key
        keyed = [i for i, line in enumerate(lines) if re.match(rb"^\s*[\w<]+:\s*\S", line)]
        if keyed:
            i = d.pick(keyed)
            head = lines[i].split(b":", 1)[0]
            lines[i] = head + b": " + d.pick(TAGS).replace(b"{cmd}", cmd)
        return b"\n".join(lines)
    if op == 8:  # line endings
        return raw.replace(b"\n", d.pick([b"\r\n", b"\r", b"\n\n", b"\x85", b"\xe2\x80\xa8"]))
    if op == 9:  # an anchor/alias bomb merged into the document
        bomb = billion_laughs(d.integer(2, 12), d.integer(2, 12)).encode()
        key = d.pick([b"joints", b"distributors", b"description", b"postures", b"urdf"])
        return raw + b"\n" + bomb + key + b": *a" + str(d.integer(0, 12)).encode() + b"\n"
    if op == 10:  # merge keys and aliases
        return raw + b"\nx: &x {drive: mecanum, joints: {LF: a}}\nwheels: {<<: *x}\n"
    if op == 11:  # a long line
        i = d.integer(0, len(lines) - 1)
        lines[i] = lines[i] + b" " + b"y" * d.integer(1000, 120_000)
        return b"\n".join(lines)
    if op == 12:  # encodings and BOMs
        text = raw.decode("utf-8", "replace")
        return d.pick([b"\xef\xbb\xbf" + raw, text.encode("utf-16"), text.encode("latin-1",
                       "replace"), raw + b"\n---\n" + raw, b"%YAML 1.1\n---\n" + raw,
                       b"%TAG ! tag:yaml.org,2002:python/object/apply:\n---\nname: !os.system "
                       b"['" + cmd + b"']\n" + raw])
    # whole-document replacements
    fixed = [b"", b"\n", b"---\n", b"...\n", b"~\n", b"null\n", b"[]\n", b"{}\n",
             b"- a\n- b\n", b"just a string\n", b"42\n", b"*x\n", b"&a [*a]\n",
             b"a: &a [*a]\nb: *a\n", b"!!python/object/apply:os.system ['" + cmd + b"']\n",
             b"\x00" * 100, b"\xff\xfe\x00\x00"]
    choice = d.integer(0, len(fixed) + 8)
    if choice < len(fixed):
        return fixed[choice]
    n = d.integer(1, 200_000)
    built: list[Callable[[], bytes]] = [
        lambda: d.binary(4096), lambda: b"[" * n, lambda: b"{" * n,
        lambda: b"{a: " * min(n, 5000), lambda: b"- " * min(n, 5000),
        lambda: b"".join(b"  " * i + b"a:\n" for i in range(min(n, 300))),
        lambda: billion_laughs().encode(), lambda: b"#" * 1_100_000,
        lambda: b"x" * 1_000_001]
    return built[choice - len(fixed)]()


_DUMPER: Any = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_PARSED = {r: yaml.load(ORIGINALS[r], Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
           for r in ROBOTS}


@dataclass
class Mutant:
    robot: str
    content: bytes
    steps: list[str] = field(default_factory=list)


# Cheapest first: hypothesis favours the first choices, and omnicar's xacro (modelled
# rollers) costs four times the others to expand.
BY_COST = ("kiwi", "skidsteer", "quadruped", "omniquad", "omnicar")


def make_mutant(d: Draw, sentinel: Path, robots: Sequence[str] = BY_COST) -> Mutant:
    """A mutant of one example description: tree mutations, text mutations, or both."""
    robot = d.pick(robots)
    original = ORIGINALS[robot]
    cmd = sentinel_command(sentinel).encode()
    mutant = Mutant(robot, original)
    mode = d.integer(0, 9)
    if mode <= 5:  # structural (most reach the schema and URDF stages)
        data = copy.deepcopy(_PARSED[robot])
        for _ in range(d.integer(1, 3)):
            data = mutate_tree(d, data)
        mutant.content = _dump(d, data)
        mutant.steps.append("tree")
    if mode >= 4:
        for _ in range(d.integer(1, 2)):
            mutant.content = mutate_text(d, mutant.content, cmd)
            mutant.steps.append("text")
    return mutant
