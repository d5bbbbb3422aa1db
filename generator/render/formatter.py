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
LAYOUTS_KEPT = 256  # in memory: the C++ files of 8 robots (key, layout and its code units and
# digits' places), at most about 12 MB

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
    """masked() of each text, in one pass over all of them."""
    return _masking(texts)[0]


class _Units:
    """Texts joined by newlines as UTF-16 code units (digits are ASCII: no unit of another
    character is one, and CPython encodes and decodes UTF-16 about as fast as it copies),
    with where each text ends and where the digits are."""

    __slots__ = ("digits", "ends", "units")

    def __init__(self, texts: list[str]) -> None:
        import numpy as np  # loaded by the stages before rendering anyway

        encoded = [text.encode("utf-16-le") for text in texts]
        self.units = np.frombuffer(b"\n\0".join(encoded), dtype="<u2")
        self.ends = np.cumsum([len(e) // 2 + 1 for e in encoded])  # past each newline
        self.digits = np.flatnonzero(_digits(self.units))

    def digits_per_text(self) -> Any:
        import numpy as np

        return np.diff(np.searchsorted(self.digits, self.ends), prepend=0)


def _masking(texts: list[str]) -> tuple[list[str], _Units]:
    """masked() of each text, and the texts' units: they are joined by newlines, and a
    newline continues no number, so each text starts as it would alone."""
    source = _Units(texts)
    raw, digits = source.units, source.digits
    out = raw.copy()
    out[digits] = ord("1")
    zeros = digits[raw[digits] == ord("0")]
    # a zero at the start, or after a unit that continues no number, starts one (raw[-1],
    # read for a zero at 0, does not matter)
    out[zeros[(zeros == 0) | ~continues_number(raw[zeros - 1])]] = ord("0")
    return _split(out.tobytes().decode("utf-16-le"), texts), source  # every character stays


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
    pieces: list[str] = []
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
    return _unmasked([_Layout(text) for text in layouts], _Units(originals))


class _Layout:
    """A layout (of a masked text) as its UTF-16 code units and where its digits are: what
    putting a text's digits back needs of it, found once per layout of a run."""

    __slots__ = ("digits", "text", "units")

    def __init__(self, text: str) -> None:
        import numpy as np

        self.text = text
        self.units = np.frombuffer(text.encode("utf-16-le"), dtype="<u2")
        self.digits = np.flatnonzero(_digits(self.units))


_NEWLINE = "\n".encode("utf-16-le")


def _unmasked(layouts: list[_Layout], source: _Units) -> list[str]:
    """unmasked() of each layout and the text of `source` at its place."""
    import numpy as np

    if not layouts:
        return []
    if [len(layout.digits) for layout in layouts] != source.digits_per_text().tolist():
        raise ValueError("a layout and its text have different digits")
    newline = np.frombuffer(_NEWLINE, dtype="<u2")
    units = np.concatenate([part for layout in layouts for part in (layout.units, newline)])
    starts = np.cumsum([0] + [len(layout.units) + 1 for layout in layouts[:-1]])
    at = np.concatenate([layout.digits + start for layout, start in zip(layouts, starts,
                                                                         strict=True)])
    units[at] = source.units[source.digits]
    return _split(units[:-1].tobytes().decode("utf-16-le"), [x.text for x in layouts])


def only_layout_changed(before: str, after: str) -> bool:
    """`after` is `before` with other whitespace and string literals split where they were
    too long (`"a b"` -> `"a "` `"b"`): the characters but `""` pairs in the same order."""
    return _tokens(before) == _tokens(after)


def _tokens(text: str) -> bytes:
    return text.encode("utf-8").translate(None, _WHITESPACE).replace(b'""', b"")


_OFF = "// clang-format off"
_ON = "// clang-format on"
# A disabled region: its marker lines and what lies between them (whole lines); _spans finds
# the same with str.find (the pattern is tried at every position of the text).
_REGION = re.compile(r"^[ \t]*// clang-format off\b[^\n]*\n(.*?)^[ \t]*// clang-format on\b",
                     re.M | re.S)
# A number literal with its sign, not part of a name: `-19.999999999999996`, `1e-05`, `0`
# (the lookahead first: only where one can start is the rest tried).
_NUMBER = re.compile(r"(?=[-+.0-9])(?<![\w.])[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)"
                     r"(?:[eE][-+]?[0-9]+)?(?![\w.])")
_PREPROCESSOR = re.compile(r"^[ \t]*#", re.M)


def _marker(text: str, marker: str, at: int) -> int:
    """Where the first `marker` from `at` on starts that only spaces and tabs precede on its
    line and no word character follows (`^[ \\t]*marker\\b`), or -1."""
    while (found := text.find(marker, at)) >= 0:
        end = found + len(marker)
        if not text[text.rfind("\n", 0, found) + 1:found].strip(" \t") and \
                (end == len(text) or not (text[end].isalnum() or text[end] == "_")):
            return found
        at = found + 1
    return -1


def _spans(text: str) -> list[tuple[int, int, int]]:
    """The matches of _REGION in `text`, in order: (start, body start, body end) of each; the
    body is _REGION's group 1 and the `on` marker ends the match."""
    spans = []
    at = 0
    while (off := _marker(text, _OFF, at)) >= 0:
        newline = text.find("\n", off + len(_OFF))
        on = -1 if newline < 0 else _marker(text, _ON, newline + 1)
        if on < 0:  # then no later `off` has an `on` after it either
            break
        spans.append((text.rfind("\n", 0, off) + 1, newline + 1, text.rfind("\n", 0, on) + 1))
        at = on + len(_ON)
    return spans


def _regions(text: str) -> list[str]:
    return [text[body:end] for _, body, end in _spans(text)] if _OFF in text else []


def collapsed(text: str) -> str:
    """`text` with every number of a disabled region (its sign too) written as `1` (regions
    with a preprocessor line are kept: `#if 0` would read as `#if 1`)."""
    if _OFF not in text:
        return text
    pieces: list[str] = []
    at = 0
    for _, body, end in _spans(text):
        region = text[body:end]
        if "#" not in region or not _PREPROCESSOR.search(region):
            pieces += (text[at:body], _NUMBER.sub("1", region))
            at = end
    pieces.append(text[at:])
    return "".join(pieces)


def restored(layout: str, original: str, plain: str | None = None) -> str | None:
    """A layout of `plain` = collapsed(original) with the regions of `original` put back
    (None when clang-format did not leave every region as it was)."""
    if _OFF not in original:
        return layout
    spans = _spans(layout)
    if [layout[body:end] for _, body, end in spans] != \
            _regions(collapsed(original) if plain is None else plain):
        return None
    pieces: list[str] = []
    at = 0
    for (_, body, end), region in zip(spans, _regions(original), strict=True):
        pieces += (layout[at:body], region)
        at = end
    pieces.append(layout[at:])
    return "".join(pieces)


# masked text -> a layout of it that only_layout_changed accepts and whose regions came back:
# the entries of this run, without reading the cache folder again (the style and the
# formatter's version cannot change within a process: _format_key is computed once).
_LAYOUTS: Recent[str, _Layout] = Recent(LAYOUTS_KEPT)


def format_cpp(files: Mapping[str, str]) -> dict[str, str]:
    """clang-format every C++ file of `files` (path -> text), one process for all of those
    whose layout the cache does not know."""
    targets = {p: t for p, t in files.items() if p.endswith(CPP_SUFFIXES)}
    plain = {p: collapsed(t) for p, t in targets.items()}  # what clang-format sees
    masks, source = _masking(list(plain.values()))
    keys = dict(zip(plain, masks, strict=True))
    directory = cache_dir("clang-format")
    known: dict[str, _Layout] = {}
    for path, key in keys.items():
        layout = _LAYOUTS.get(key)
        if layout is None:
            text = _cached(directory, key)
            if text is None or not only_layout_changed(key, text):  # none, or damaged
                continue
            layout = _Layout(text)
        known[path] = layout
    # every layout known (most robots of a run): the digits found while masking are put back
    done = _put_back(known, plain, targets, source if len(known) == len(plain) else None)
    for path in done:
        _LAYOUTS.put(keys[path], known[path])
    todo = {p: keys[p] for p in targets if p not in done}
    if todo:
        layouts = run_clang_format(todo)
        intact = {p: _Layout(layout) for p, layout in layouts.items()
                  if only_layout_changed(todo[p], layout)}
        formatted = _put_back(intact, plain, targets)
        for path in formatted:
            _remember(directory, todo[path], intact[path].text)
            _LAYOUTS.put(todo[path], intact[path])
        done.update(formatted)
        direct = {p: targets[p] for p in layouts if p not in formatted}
        done.update(run_clang_format(direct) if direct else {})
    return {p: done.get(p, t) for p, t in files.items()}


def _put_back(layouts: Mapping[str, _Layout], plain: Mapping[str, str],
              targets: Mapping[str, str], source: _Units | None = None) -> dict[str, str]:
    """Each layout (of the masked plain text) with its text's digits and regions put back;
    a layout whose regions clang-format changed is left out. `source`: the units of the
    plain texts of `layouts`, in their order, when already known."""
    paths = list(layouts)
    texts = _unmasked([layouts[p] for p in paths],
                      source or _Units([plain[p] for p in paths]))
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
