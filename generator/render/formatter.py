"""Generated C++ formatted by the pinned clang-format and the committed style, and the cache
that spares most robots the formatter.

clang-format decides where whitespace goes from the tokens' kinds and lengths, not from the
digits, with two exceptions that both sit in a number's first character: `#if 0` (its block is
left as it is) and a `0x` prefix (MSVC lexing of `0x12e+1`). The cache is therefore keyed by
the text with every digit written as `1` but a zero that starts a number (`0.0125` -> `0.1111`,
`25` -> `11`, `0x7f` -> `0x1f`, `v01` -> `v11`): a number keeps its length and kind. A robot
whose numbers differ from one formatted before (a fleet's variants: other wheel positions,
other motor ids, another number in the name) takes that layout and gets its own digits back, in
order. An entry is kept only when formatting changed nothing but whitespace and split long
string literals, so the digits of the formatted text are exactly those of the input, in the
same order; anything else (a comment clang-format would add) is formatted as it is, not cached.
A damaged entry (more than that differs from its key) is not used.

A region between a `// clang-format off` line and a `// clang-format on` line is left by
clang-format exactly as it is, so its numbers' lengths cannot move anything: the key holds it
with every number (sign and exponent included) written as `1` (a table of a robot's geometry
is then the same key for every robot of that layout, whatever the lengths of its numbers), and
the region comes back from the text itself. A region with a preprocessor line, or one
clang-format did not leave as it was, is formatted as it is.
tests/unit/test_formatter.py checks the equality against clang-format on changed digits and
lengths.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import subprocess
import tempfile
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from typing import Any

from generator.base.errors import MulinexError
from generator.base.resources import cache_dir, resource, room_made

CLANG_FORMAT_STYLE = resource("templates") / "style.clang-format"
CPP_SUFFIXES = (".hpp", ".cpp", ".h")
CACHE_ENTRIES = 4000  # about 200 MB at most; when full, the older half is removed

# Bytes that continue a number or a name: a zero after one of them is masked.
_CONTINUES = b"0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_."
_WHITESPACE = b" \t\n\r\v\f"  # all clang-format moves


class FormatError(MulinexError):
    """clang-format failed: a bug in mulinex-gen, not in the description."""


@cache
def clang_format_style() -> str:
    return CLANG_FORMAT_STYLE.read_text(encoding="utf-8").rstrip("\n")


def masked(text: str) -> str:
    """`text` as the cache sees it: every digit a `1` but a zero that starts a number."""
    import numpy as np  # loaded by the stages before rendering anyway

    # digits are ASCII: no byte of a multi-byte UTF-8 character is one
    raw = np.frombuffer(text.encode("utf-8"), dtype=np.uint8)
    digit = (raw >= ord("0")) & (raw <= ord("9"))
    kept = raw == ord("0")
    kept[1:] &= ~_continues()[raw[:-1]]
    return np.where(digit & ~kept, np.uint8(ord("1")), raw).astype(np.uint8).tobytes() \
        .decode("utf-8")


@cache
def _continues() -> Any:
    import numpy as np

    table = np.zeros(256, dtype=bool)
    table[list(_CONTINUES)] = True
    return table


def unmasked(formatted: str, original: str) -> str:
    """The layout `formatted` (of masked(original), only whitespace changed) with the digits
    of `original` put back, in order (only_layout_changed(masked(original), formatted)
    holds: the same digits, in the same order)."""
    import numpy as np

    layout = np.frombuffer(formatted.encode("utf-8"), dtype=np.uint8).copy()
    source = np.frombuffer(original.encode("utf-8"), dtype=np.uint8)
    at = (layout >= ord("0")) & (layout <= ord("9"))
    digits = source[(source >= ord("0")) & (source <= ord("9"))]
    if int(at.sum()) != digits.size:
        raise ValueError("a layout and its text have different digits")
    layout[at] = digits
    return layout.tobytes().decode("utf-8")


def only_layout_changed(before: str, after: str) -> bool:
    """`after` is `before` with other whitespace and string literals split where they were
    too long (`"a b"` -> `"a "` `"b"`): the characters but `""` pairs in the same order."""
    return _tokens(before) == _tokens(after)


def _tokens(text: str) -> bytes:
    return text.encode("utf-8").translate(None, _WHITESPACE).replace(b'""', b"")


_OFF = "// clang-format off"
# A disabled region: its marker lines and what lies between them (whole lines).
_REGION = re.compile(r"^[ \t]*// clang-format off\b[^\n]*\n(.*?)^[ \t]*// clang-format on\b",
                     re.M | re.S)
# A number literal with its sign, not part of a name: `-19.999999999999996`, `1e-05`, `0`.
_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?(?![\w.])")


def _regions(text: str) -> list[str]:
    return [m.group(1) for m in _REGION.finditer(text)] if _OFF in text else []


def collapsed(text: str) -> str:
    """`text` with every number of a disabled region (its sign too) written as `1` (regions
    with a preprocessor line are kept: `#if 0` would read as `#if 1`)."""
    def collapse(m: re.Match[str]) -> str:
        body = m.group(1)
        if re.search(r"^[ \t]*#", body, re.M):
            return m.group(0)
        start = m.start(1) - m.start(0)
        head, tail = m.group(0)[:start], m.group(0)[start + len(body):]
        return head + _NUMBER.sub("1", body) + tail

    return _REGION.sub(collapse, text) if _OFF in text else text


def restored(layout: str, original: str, plain: str | None = None) -> str | None:
    """A layout of `plain` = collapsed(original) with the regions of `original` put back
    (None when clang-format did not leave every region as it was)."""
    if _OFF not in original:
        return layout
    if _regions(layout) != _regions(collapsed(original) if plain is None else plain):
        return None
    regions = iter(_regions(original))

    def put_back(m: re.Match[str]) -> str:
        start, end = m.start(1) - m.start(0), m.end(1) - m.start(0)
        return m.group(0)[:start] + next(regions) + m.group(0)[end:]

    return _REGION.sub(put_back, layout)


def format_cpp(files: Mapping[str, str]) -> dict[str, str]:
    """clang-format every C++ file of `files` (path -> text), one process for all of those
    whose layout the cache does not know."""
    targets = {p: t for p, t in files.items() if p.endswith(CPP_SUFFIXES)}
    plain = {p: collapsed(t) for p, t in targets.items()}  # what clang-format sees
    keys = {p: masked(t) for p, t in plain.items()}
    directory = cache_dir("clang-format")
    done: dict[str, str] = {}
    for path, key in keys.items():
        layout = _cached(directory, key)
        if layout is not None and only_layout_changed(key, layout):  # an intact entry
            text = restored(unmasked(layout, plain[path]), targets[path], plain[path])
            if text is not None:
                done[path] = text
    todo = {p: keys[p] for p in targets if p not in done}
    if todo:
        layouts = run_clang_format(todo)
        direct = {}
        for path, layout in layouts.items():
            text = restored(unmasked(layout, plain[path]), targets[path], plain[path]) \
                if only_layout_changed(todo[path], layout) else None
            if text is not None:
                _remember(directory, todo[path], layout)
                done[path] = text
            else:
                direct[path] = targets[path]
        done.update(run_clang_format(direct) if direct else {})
    return {p: done.get(p, t) for p, t in files.items()}


def _cached(directory: Path | None, key: str) -> str | None:
    if directory is None:
        return None
    with contextlib.suppress(OSError, UnicodeDecodeError), \
            open(_entry(directory, key), encoding="utf-8") as f:
        return f.read()
    return None


def clang_format_binary() -> str:
    import clang_format

    return str(clang_format.get_executable("clang-format"))


@cache
def _format_key() -> str:
    """What formatting depends on besides the text: the style and the formatter's version."""
    import clang_format

    binary = Path(clang_format_binary())
    version = getattr(clang_format, "__version__", "") or str(binary.stat().st_size)
    return hashlib.sha256((clang_format_style() + "\0" + version + "\0masked").encode()) \
        .hexdigest()


def _entry(directory: Path, key: str) -> str:
    """A cache entry's path as a plain string: pathlib interns every name it parses, and a
    run over many robots would keep every entry name it ever looked up."""
    return os.path.join(directory, hashlib.sha256((_format_key() + key).encode()).hexdigest())


def _remember(directory: Path | None, key: str, layout: str) -> None:
    if directory is None or not room_made(directory, CACHE_ENTRIES):
        return
    entry = _entry(directory, key)
    head, name = os.path.split(entry)
    tmp = os.path.join(head, f".{name}.{os.getpid()}.tmp")
    try:  # write-then-rename: a concurrent reader never sees half an entry
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(layout)
        os.replace(tmp, entry)
    except OSError:
        pass


def run_clang_format(targets: Mapping[str, str]) -> dict[str, str]:
    """clang-format itself on every text of `targets` (path -> text), in one process; one
    text goes through a pipe (no scratch files to create and remove)."""
    if len(targets) == 1:
        ((path, text),) = targets.items()
        return {path: _clang_format(["--assume-filename=" + os.path.basename(path)], text)}
    with tempfile.TemporaryDirectory(prefix="mulinex-gen-fmt-") as tmp:
        paths = []
        for i, (path, text) in enumerate(sorted(targets.items())):
            local = os.path.join(tmp, f"{i}{os.path.splitext(path)[1]}")
            with open(local, "w", encoding="utf-8") as f:
                f.write(text)
            paths.append((path, local))
        _clang_format(["-i", *(p for _, p in paths)])
        found = {}
        for path, local in paths:
            with open(local, encoding="utf-8") as f:
                found[path] = f.read()
        return found


def _clang_format(args: list[str], text: str | None = None) -> str:
    cmd = [clang_format_binary(), f"--style=file:{CLANG_FORMAT_STYLE}", *args]
    result = subprocess.run(cmd, input=text, capture_output=True, text=True, check=False,
                            encoding="utf-8", env={**os.environ, "LC_ALL": "C"})
    if result.returncode != 0:
        raise FormatError(f"clang-format failed: {result.stderr.strip()}")
    return result.stdout
