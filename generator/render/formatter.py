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
The layouts of a run are also kept in memory (base/recent.py, the most recently used
LAYOUTS_KEPT of them, under the same key), so the next robots of the run neither read the
cache folder nor check an entry again; the texts of a robot are masked and get their digits
back in one pass over all of them.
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
from generator.base.recent import Recent
from generator.base.resources import cache_dir, resource, room_made

CLANG_FORMAT_STYLE = resource("templates") / "style.clang-format"
CPP_SUFFIXES = (".hpp", ".cpp", ".h")
CACHE_ENTRIES = 4000  # about 200 MB at most; when full, the older half is removed
LAYOUTS_KEPT = 256  # in memory: the C++ files of 8 robots (key and layout), at most about 8 MB

# Characters that continue a number or a name: a zero after one of them is masked
# (continues_number).
_CONTINUES = b"0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_."
_WHITESPACE = b" \t\n\r\v\f"  # all clang-format moves


class FormatError(MulinexError):
    """clang-format failed: a bug in mulinex-gen, not in the description."""


@cache
def clang_format_style() -> str:
    return CLANG_FORMAT_STYLE.read_text(encoding="utf-8").rstrip("\n")


def masked(text: str) -> str:
    """`text` as the cache sees it: every digit a `1` but a zero that starts a number."""
    return masked_texts([text])[0]


def masked_texts(texts: list[str]) -> list[str]:
    """masked() of each text, in one pass over all of them: they are joined by newlines, and
    a newline continues no number, so each text starts as it would alone."""
    import numpy as np  # loaded by the stages before rendering anyway

    # UTF-16 code units (digits are ASCII: no unit of another character is one), which
    # CPython encodes and decodes about as fast as it copies
    raw = np.frombuffer("\n".join(texts).encode("utf-16-le"), dtype="<u2")
    kept = raw == ord("0")
    kept[1:] &= ~continues_number(raw[:-1])
    one = _digits(raw) & ~kept
    out = raw - (raw - np.uint16(ord("1"))) * one  # "1" where `one`, else unchanged
    return _split(out.tobytes().decode("utf-16-le"), texts)  # every character stays


def _digits(units: Any) -> Any:
    import numpy as np

    return (units - np.uint16(ord("0"))) < 10  # unsigned: below "0" wraps around


def continues_number(units: Any) -> Any:
    """Which of the UTF-16 code units `units` continue a number or a name (_CONTINUES)."""
    import numpy as np

    letter = ((units | np.uint16(0x20)) - np.uint16(ord("a"))) < 26  # either case
    return _digits(units) | letter | (units == ord("_")) | (units == ord("."))


def _split(joined: str, texts: list[str]) -> list[str]:
    """`joined` ("\\n".join of texts of the lengths of `texts`) cut back into its texts."""
    pieces = []
    at = 0
    for text in texts:
        pieces.append(joined[at:at + len(text)])
        at += len(text) + 1
    return pieces


def unmasked(formatted: str, original: str) -> str:
    """The layout `formatted` (of masked(original), only whitespace changed) with the digits
    of `original` put back, in order (only_layout_changed(masked(original), formatted)
    holds: the same digits, in the same order)."""
    return unmasked_texts([formatted], [original])[0]


def unmasked_texts(layouts: list[str], originals: list[str]) -> list[str]:
    """unmasked() of each pair, in one pass over all of them."""
    import numpy as np

    encoded = [text.encode("utf-16-le") for text in layouts]
    sources = [text.encode("utf-16-le") for text in originals]
    layout = np.frombuffer(b"\n\0".join(encoded), dtype="<u2").copy()
    source = np.frombuffer(b"\n\0".join(sources), dtype="<u2")
    at = _digits(layout)
    from_source = _digits(source)
    if _digits_per_text(at, encoded) != _digits_per_text(from_source, sources):
        raise ValueError("a layout and its text have different digits")
    layout[at] = source[from_source]
    return _split(layout.tobytes().decode("utf-16-le"), layouts)


def _digits_per_text(digits: Any, texts: list[bytes]) -> list[int]:
    """How many of `digits` (one flag per code unit of the newline-joined UTF-16 `texts`)
    each text has."""
    import numpy as np

    counts = []
    at = 0
    for text in texts:
        units = len(text) // 2
        counts.append(int(np.count_nonzero(digits[at:at + units])))
        at += units + 1
    return counts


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


# masked text -> a layout of it that only_layout_changed accepts and whose regions came back:
# the entries of this run, without reading the cache folder again (the style and the
# formatter's version cannot change within a process: _format_key is computed once).
_LAYOUTS: Recent[str, str] = Recent(LAYOUTS_KEPT)


def format_cpp(files: Mapping[str, str]) -> dict[str, str]:
    """clang-format every C++ file of `files` (path -> text), one process for all of those
    whose layout the cache does not know."""
    targets = {p: t for p, t in files.items() if p.endswith(CPP_SUFFIXES)}
    plain = {p: collapsed(t) for p, t in targets.items()}  # what clang-format sees
    keys = dict(zip(plain, masked_texts(list(plain.values())), strict=True))
    directory = cache_dir("clang-format")
    known: dict[str, str] = {}
    for path, key in keys.items():
        layout = _LAYOUTS.get(key)
        if layout is None:
            layout = _cached(directory, key)
            if layout is None or not only_layout_changed(key, layout):  # none, or damaged
                continue
        known[path] = layout
    done = _put_back(known, plain, targets)
    for path in done:
        _LAYOUTS.put(keys[path], known[path])
    todo = {p: keys[p] for p in targets if p not in done}
    if todo:
        layouts = run_clang_format(todo)
        intact = {p: layout for p, layout in layouts.items()
                  if only_layout_changed(todo[p], layout)}
        formatted = _put_back(intact, plain, targets)
        for path in formatted:
            _remember(directory, todo[path], intact[path])
            _LAYOUTS.put(todo[path], intact[path])
        done.update(formatted)
        direct = {p: targets[p] for p in layouts if p not in formatted}
        done.update(run_clang_format(direct) if direct else {})
    return {p: done.get(p, t) for p, t in files.items()}


def _put_back(layouts: Mapping[str, str], plain: Mapping[str, str],
              targets: Mapping[str, str]) -> dict[str, str]:
    """Each layout (of the masked plain text) with its text's digits and regions put back;
    a layout whose regions clang-format changed is left out."""
    paths = list(layouts)
    texts = unmasked_texts([layouts[p] for p in paths], [plain[p] for p in paths])
    done = {}
    for path, text in zip(paths, texts, strict=True):
        whole = restored(text, targets[path], plain[path])
        if whole is not None:
            done[path] = whole
    return done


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
