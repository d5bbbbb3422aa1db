"""Stage 1 — load: the description YAML with source marks, and the URDF text behind it.

YAML is *composed* (never constructed) with PyYAML's safe composer, then converted to
plain Python values by hand so that every value keeps its line and column, duplicate keys
are reported with both lines, tags that would build objects are refused, and alias
expansion is bounded. xacro is the real `xacro` package; `$(find pkg)` is resolved through
the description's `urdf.packages`, so no ROS installation is needed.
"""

from __future__ import annotations

import contextlib
import difflib
import errno
import gc
import hashlib
import io
import math
import os
import re
import stat
import tempfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from generator.base.diagnostics import Diagnostic, Mark, display_path
from generator.base.errors import MulinexError, UsageError
from generator.base.resources import cache_dir, room_made
from generator.source.urdf_location import UrdfSource

PathKey = tuple[str | int, ...]

# Bounds that keep hostile input cheap: alias bombs and pathological nesting.
MAX_NODES = 50_000
MAX_DEPTH = 64
MAX_FILE_BYTES = 1_000_000
# Characters of all keys and scalars after alias expansion: an alias of a long string
# repeated many times stays under MAX_NODES but would make every later stage (and the
# reprs in error messages) handle gigabytes.
MAX_CHARS = 2 * MAX_FILE_BYTES
# Kept xacro expansions (diagnostics name their lines): at most about this many files.
EXPANSIONS = 1024

_TAG = "tag:yaml.org,2002:"
_SCALAR_TAGS = {
    f"{_TAG}str",
    f"{_TAG}int",
    f"{_TAG}float",
    f"{_TAG}bool",
    f"{_TAG}null",
    f"{_TAG}timestamp",  # kept as its text: dates are never meaningful here
}
_Loader: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


@dataclass(frozen=True)
class SourceDoc:
    """A YAML document as plain data plus the source position of every value and key."""

    file: Path
    data: Any
    marks: Mapping[PathKey, Mark] = field(default_factory=dict)
    key_marks: Mapping[PathKey, Mark] = field(default_factory=dict)

    def mark(self, path: PathKey) -> Mark:
        """Position of the value at `path`, or of its nearest ancestor that exists."""
        for n in range(len(path), -1, -1):
            found = self.marks.get(path[:n])
            if found is not None:
                return found
        return Mark(1, 1)

    def key_mark(self, path: PathKey) -> Mark:
        """Position of the key naming `path` (falls back to the value position)."""
        return self.key_marks.get(path) or self.mark(path)

    def get(self, path: PathKey, default: Any = None) -> Any:
        node = self.data
        for part in path:
            in_list = (isinstance(part, int) and isinstance(node, list)
                       and -len(node) <= part < len(node))
            if not (in_list or (isinstance(node, dict) and part in node)):
                return default
            node = node[part]
        return node


def dotted(path: PathKey) -> str:
    """`('homing', 'joints', 'LF_HFE', 'qf')` -> `homing.joints.LF_HFE.qf`; lists as `[i]`."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + printable(part)
    return out


def _mark(node: yaml.Node) -> Mark:
    return Mark(node.start_mark.line + 1, node.start_mark.column + 1)


def _where(first: Mark, again: Mark) -> str:
    """`line 2, again at line 5`; with columns when both are on one line (flow mappings)."""
    if first.line == again.line:
        return (f"line {first.line}, column {first.column}, again at line {again.line}, "
                f"column {again.column}")
    return f"line {first.line}, again at line {again.line}"


def printable(text: str) -> str:
    """`text` on one line for a message: control, format and separator characters (newline,
    NUL, bidi overrides, ...) escaped as Python does in a repr, everything else kept."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else ascii(c)[1:-1] for c in text)


def _is_empty(node: yaml.Node) -> bool:
    """An implicit null: nothing written after `key:`."""
    return (isinstance(node, yaml.ScalarNode) and node.tag == f"{_TAG}null" and node.value == ""
            and not node.style)


class _Converter:
    """Turns a composed node graph into plain values, recording marks and problems."""

    def __init__(self, file: Path) -> None:
        self.file = file
        self.marks: dict[PathKey, Mark] = {}
        self.key_marks: dict[PathKey, Mark] = {}
        self.diagnostics: list[Diagnostic] = []
        self.nodes = 0
        self.chars = 0
        self.stopped = False

    def error(self, node: yaml.Node, path: PathKey, message: str) -> None:
        self.diagnostics.append(Diagnostic(self.file, _mark(node), dotted(path), message))

    def stop(self, path: PathKey, message: str) -> None:
        """Give up on an alias expansion that is too large or too deep.

        The node's own mark is where its anchor was defined, which can be far from the
        aliases that blow it up; the top-level key that reaches it is where to look.
        """
        self.stopped = True
        mark = self.key_marks.get(path[:1]) or Mark(1, 1)
        self.diagnostics.append(Diagnostic(self.file, mark, dotted(path), message))

    def convert(self, node: yaml.Node, path: PathKey, depth: int) -> Any:
        self.nodes += 1
        if self.stopped:
            return None
        if self.nodes > MAX_NODES:
            self.stop(path, f"the document expands to more than {MAX_NODES} values "
                      "(anchors/aliases); write the values out or simplify the aliases")
            return None
        if depth > MAX_DEPTH:
            # Text nested this deep is refused before composing: this is nesting via aliases.
            self.stop(path, f"nesting is deeper than {MAX_DEPTH} levels (anchors/aliases); "
                      "a robot description is never this deep")
            return None
        if isinstance(node, yaml.ScalarNode):
            self.chars += len(node.value)
            if self.chars > MAX_CHARS:
                self.stop(path, f"the document expands to more than {MAX_CHARS} characters "
                          "(anchors/aliases of long text); write the values out or simplify "
                          "the aliases")
                return None
        self.marks.setdefault(path, _mark(node))
        if isinstance(node, yaml.MappingNode):
            return self._mapping(node, path, depth)
        if isinstance(node, yaml.SequenceNode):
            return self._sequence(node, path, depth)
        return self._scalar(node, path)

    def _tag_ok(self, node: yaml.Node, path: PathKey, expected: str) -> bool:
        if node.tag == f"{_TAG}{expected}":
            return True
        tag = "!!" + node.tag.removeprefix(_TAG) if node.tag.startswith(_TAG) else node.tag
        self.error(node, path, f"the YAML tag {tag} is not allowed; remove it (only plain "
                   "YAML values are accepted)")
        return False

    def _mapping(self, node: yaml.MappingNode, path: PathKey, depth: int) -> Any:
        if not self._tag_ok(node, path, "map"):
            return None
        out: dict[str, Any] = {}
        first: dict[str, Mark] = {}
        for key_node, value_node in self._merged_pairs(node, path):
            if not isinstance(key_node, yaml.ScalarNode):
                if key_node.tag in (f"{_TAG}seq", f"{_TAG}map"):
                    self.error(key_node, path, "a key must be a plain name, not a list or "
                               "mapping")
                else:
                    self._tag_ok(key_node, path, "str")
                continue
            if key_node.tag not in _SCALAR_TAGS:
                self._tag_ok(key_node, path, "str")
                continue
            self.chars += len(key_node.value)
            # Keys are names: take their text, so `1:` or `on:` stay the names they look like.
            key = str(key_node.value)
            child = (*path, key)
            if key in first:
                self.error(key_node, child, f"duplicate key {key!r} (first defined at "
                           f"{_where(first[key], _mark(key_node))}); keep one of them")
                continue
            first[key] = self.key_marks[child] = _mark(key_node)
            if _is_empty(value_node):
                # `key:` with nothing after it: the key is where a human looks for the value.
                self.marks.setdefault(child, _mark(key_node))
            out[key] = self.convert(value_node, child, depth + 1)
        return out

    def _merged_pairs(
        self, node: yaml.MappingNode, path: PathKey, inside: frozenset[int] = frozenset()
    ) -> list[tuple[yaml.Node, yaml.Node]]:
        """The pairs of `node` with YAML merge keys (`<<: *defaults`) expanded, recursively
        as PyYAML does: explicit keys win over merged ones, earlier sources over later ones.
        `inside` holds the mappings being expanded, so a mapping merging itself stops."""
        merge = _MERGE
        if not any(k.tag == merge for k, _ in node.value):
            pairs: list[tuple[yaml.Node, yaml.Node]] = node.value
            return pairs  # no merge key (most mappings): the pairs as written
        explicit = [(k, v) for k, v in node.value if k.tag != merge]
        names = {k.value for k, _ in explicit if isinstance(k, yaml.ScalarNode)}
        merged: list[tuple[yaml.Node, yaml.Node]] = []
        inside = inside | {id(node)}
        for key_node, value_node in node.value:
            if key_node.tag != merge:
                continue
            several = isinstance(value_node, yaml.SequenceNode)
            if several and not self._tag_ok(value_node, path, "seq"):
                continue
            sources = value_node.value if several else [value_node]
            for source in sources:
                if not isinstance(source, yaml.MappingNode):
                    if source.tag in _SCALAR_TAGS or source.tag == f"{_TAG}seq":
                        self.error(source, path, "a merge key `<<` needs a mapping (or a list "
                                   "of them)")
                    else:
                        self._tag_ok(source, path, "map")
                    continue
                if not self._tag_ok(source, path, "map"):
                    continue
                if id(source) in inside or len(inside) > MAX_DEPTH:
                    self.error(key_node, path, "a merge key `<<` merges a mapping into itself; "
                               "remove it")
                    continue
                for k, v in self._merged_pairs(source, path, inside):
                    self.nodes += 1
                    if self.nodes > MAX_NODES:
                        return merged + explicit  # convert() reports the bound
                    if isinstance(k, yaml.ScalarNode) and k.value not in names:
                        names.add(k.value)
                        merged.append((k, v))
        return merged + explicit

    def _sequence(self, node: yaml.SequenceNode, path: PathKey, depth: int) -> Any:
        if not self._tag_ok(node, path, "seq"):
            return None
        return [self.convert(item, (*path, i), depth + 1) for i, item in enumerate(node.value)]

    def _scalar(self, node: yaml.Node, path: PathKey) -> Any:
        if node.tag not in _SCALAR_TAGS:
            self._tag_ok(node, path, "str")
            return None
        plain = not getattr(node, "style", None)
        text = str(node.value)
        if not (text.isascii() or _encodable(text)):
            self.error(node, path, "the text contains a lone surrogate (an escape such as "
                       "\\ud800), which is not a Unicode character; remove it")
            return None
        if node.tag.endswith("str") and plain and _EXPONENT.fullmatch(text):
            # YAML 1.1 (PyYAML) reads 5e-2 as text; YAML 1.2 and every human read a number.
            return self._finite(node, path, float(text))
        if node.tag.endswith(("str", "timestamp")):
            return text
        try:
            # The safe constructor's function of the tag (what construct_object calls for a
            # scalar, without its bookkeeping of the objects made).
            value = _CONSTRUCTOR.yaml_constructors[node.tag](_CONSTRUCTOR, node)
        except (yaml.YAMLError, ValueError, OverflowError):
            return text
        if isinstance(value, int) and not isinstance(value, bool):
            try:
                float(value)
            except OverflowError:
                shown = printable(text)
                shown = shown if len(shown) <= 40 else shown[:37] + "..."
                self.error(node, path, f"{shown} is too large to be a number (beyond 1.8e308); "
                           "write a real value")
                return None
        if isinstance(value, float):
            return self._finite(node, path, value)
        return value

    def _finite(self, node: yaml.Node, path: PathKey, value: float) -> float | None:
        if math.isfinite(value):
            return value
        self.error(node, path, f"{printable(str(node.value))} is not a finite number; write a "
                   "real value")
        return None


def _encodable(text: str) -> bool:
    """False when `text` holds a lone surrogate (it could not be written as UTF-8)."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


_CONSTRUCTOR = yaml.SafeLoader("")
_MERGE = f"{_TAG}merge"
_EXPONENT = re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)[eE][-+]?[0-9]+$")


def load_yaml(file: Path) -> tuple[SourceDoc, list[Diagnostic]]:
    """Parse `file`; a missing or unreadable file is a UsageError, bad content diagnostics."""
    try:
        raw = file.read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot read {file}: {exc.strerror}") from exc
    return parse_yaml(raw, file)


def parse_yaml(raw: bytes, file: Path) -> tuple[SourceDoc, list[Diagnostic]]:
    if len(raw) > MAX_FILE_BYTES:
        return _fail(file, Mark(1, 1), f"the file is larger than {MAX_FILE_BYTES} bytes; "
                     "a robot description is a few kilobytes")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        return _fail(file, Mark(line, col), "the file is not valid UTF-8 text; save it as UTF-8")
    try:
        node = _composed(text)
        deep = _too_deep(text) if node is _UNKNOWN else _deepest(node)
        if deep is not None:
            return _fail(file, deep, f"nesting is deeper than {MAX_DEPTH} levels; a robot "
                         "description is never this deep")
        if node is _UNKNOWN:
            node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        where, message = _syntax_error(exc, text)
        return _fail(file, where, f"YAML syntax error: {message}")
    except yaml.reader.ReaderError as exc:
        before = text[: exc.position]
        where = Mark(before.count("\n") + 1, exc.position - (before.rfind("\n") + 1) + 1)
        return _fail(file, where, f"the file contains the character #x{exc.character:02x}, which "
                     f"YAML does not allow ({exc.reason}); remove it")
    except yaml.YAMLError as exc:
        detail = " ".join(str(exc).split())
        return _fail(file, Mark(1, 1), f"YAML error: {detail}; fix the YAML syntax")
    except RecursionError:
        return _fail(file, Mark(1, 1), "nesting is too deep to read; simplify the file")
    if node is None:
        return SourceDoc(file, None, {(): Mark(1, 1)}), []
    converter = _Converter(file)
    data = converter.convert(node, (), 0)
    return SourceDoc(file, data, converter.marks, converter.key_marks), converter.diagnostics


# Every collection starts at one of these characters (a block sequence's "-", a mapping's
# first ":" or "?", a flow "[" or "{"), so their count bounds the nesting: a text with at
# most _COMPOSABLE of them is composed at once, the C composer cannot recurse deeply.
_INDICATORS = "-:?[{"
_COMPOSABLE = 16 * MAX_DEPTH
_UNKNOWN = object()


def _composed(text: str) -> Any:
    """The node of `text`, composed at once when that is safe (few indicators) and gives
    what measuring the nesting first gives (no error, whose report could depend on the order:
    then _UNKNOWN, and the text is measured, then composed)."""
    if sum(text.count(c) for c in _INDICATORS) > _COMPOSABLE:
        return _UNKNOWN
    try:
        return yaml.compose(text, Loader=_Loader)
    except Exception:  # whatever it is, measuring first reports it as before
        return _UNKNOWN


def _deepest(node: yaml.Node | None) -> Mark | None:
    """_too_deep of the text `node` was composed from: where the first collection in document
    order nested deeper than MAX_DEPTH starts. Depth first, in document order; a node met
    again is an alias, where no collection starts."""
    seen: set[int] = set()
    stack: list[tuple[yaml.Node, int]] = [] if node is None else [(node, 1)]
    while stack:
        item, depth = stack.pop()
        if id(item) in seen or isinstance(item, yaml.ScalarNode):
            continue
        seen.add(id(item))
        if depth > MAX_DEPTH:
            return Mark(item.start_mark.line + 1, item.start_mark.column + 1)
        inside = [n for pair in item.value for n in pair] \
            if isinstance(item, yaml.MappingNode) else item.value
        stack.extend((n, depth + 1) for n in reversed(inside))
    return None


def _too_deep(text: str) -> Mark | None:
    """Where the text nests deeper than MAX_DEPTH, found from the event stream.

    The C composer recurses once per level without a limit: a few hundred thousand `[`
    would overflow the C stack (a crash, not an exception), so nesting is measured first.
    """
    depth = 0
    for event in yaml.parse(text, Loader=_Loader):
        if isinstance(event, yaml.CollectionStartEvent):
            depth += 1
            if depth > MAX_DEPTH:
                at = event.start_mark
                return Mark(at.line + 1, at.column + 1) if at is not None else Mark(1, 1)
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1
    return None


def _syntax_error(exc: yaml.MarkedYAMLError, text: str) -> tuple[Mark, str]:
    """Where a human should look, and PyYAML's problem with the construct and a likely fix."""
    problem = (exc.problem or exc.context or "invalid YAML").removeprefix("but ")
    context, start = exc.context, exc.context_mark
    at = exc.problem_mark or start
    if at is None:
        return Mark(1, 1), f"{problem}; fix the YAML syntax"
    lines = text.splitlines()
    line = lines[at.line] if at.line < len(lines) else ""
    char = line[at.column] if at.column < len(line) else ""
    where = Mark(at.line + 1, at.column + 1)
    if context and exc.problem and start is not None and "end of stream" in problem:
        # The end of the file is no place to look: point at what was left open.
        opened = context.removeprefix("while scanning ").removeprefix("while parsing ")
        return Mark(start.line + 1, start.column + 1), \
            f"{opened} that starts here is not closed before the end of the file; close it"
    if context and exc.problem and start is not None and (
            (start.line, start.column) != (at.line, at.column)):
        problem += f" ({context} at line {start.line + 1}, column {start.column + 1})"
    if char == "\t":
        return where, f"{problem}: a tab; indent YAML with spaces"
    if "cannot start any token" in problem and char:
        return where, f"{problem}: {char!r}; quote the value"
    if problem.startswith("mapping values are not allowed"):
        # PyYAML points at the colon; the mistake is the key (or value) it belongs to.
        begin = at.column
        while begin > 0 and not line[begin - 1].isspace():
            begin -= 1
        return Mark(at.line + 1, begin + 1), \
            f"{problem}; check the indentation, or quote a value that contains ': '"
    if problem == "found undefined alias" and char == "*":
        name = line[at.column:].split()[0].rstrip(",]}")
        return where, f"{problem} {name}; define the anchor &{name[1:]} before using it"
    return where, f"{problem}; fix the YAML syntax"


def _fail(file: Path, mark: Mark, message: str) -> tuple[SourceDoc, list[Diagnostic]]:
    return SourceDoc(file, None, {(): mark}), [Diagnostic(file, mark, "", message)]


# --------------------------------------------------------------------------- URDF / xacro


class UrdfLoadError(MulinexError):
    """xacro or the file system refused the robot model; the message quotes the cause, and
    `where` is the xacro file and position of the cause when it can be determined."""

    def __init__(self, message: str, where: tuple[Path, Mark] | None = None) -> None:
        super().__init__(message)
        self.where = where


@contextlib.contextmanager
def _xacro_find(packages: Mapping[str, Path]) -> Iterator[None]:
    """Resolve `$(find pkg)` and `${find('pkg')}` from `packages`, falling back to ament."""
    from xacro import substitution_args as sa

    original = sa._eval_find

    def find(pkg: str) -> str:
        if pkg in packages:
            return str(packages[pkg])
        try:
            return str(original(pkg))
        except Exception as exc:  # ament_index missing, or package unknown to it
            near = difflib.get_close_matches(pkg, list(packages), n=1, cutoff=0.6)
            known = f" (did you mean {near[0]!r}?)" if near else ""
            raise sa.SubstitutionException(
                f"$(find {pkg}): package {pkg!r} is not in urdf.packages{known}; map it to its "
                f"directory there (e.g. `packages: {{{pkg}: ../{pkg}}}`)"
            ) from exc

    sa._eval_find = find
    sa._eval_dict["find"] = find
    try:
        yield
    finally:
        sa._eval_find = original
        sa._eval_dict["find"] = original


_XACRO_NAMESPACE = re.compile(r"""xmlns:xacro\s*=\s*["']""")


def needs_xacro(text: str) -> bool:
    """Whether a file that is not named .xacro holds xacro markup: vendors ship xacro in
    `.urdf` files and run xacro on them in their launch files."""
    return bool(_XACRO_NAMESPACE.search(text)) or "${" in text or "$(" in text


@dataclass(frozen=True)
class Expanded:
    """The URDF XML text of a urdf.file, and where its lines are shown (UrdfSource)."""

    text: str
    source: UrdfSource


def expand_urdf(file: Path, args: Mapping[str, str], packages: Mapping[str, Path]) -> str:
    """The URDF XML text of `file` (see `expand`)."""
    return expand(file, args, packages).text


def _file_problem(file: Path) -> str | None:
    """Why `file` cannot be read as a URDF, in the words of its file-system case."""
    shown = printable(display_path(file))[:200]
    try:
        mode = file.stat().st_mode
    except OSError as exc:  # e.g. a name longer than the file system allows
        if exc.errno == errno.ELOOP:
            return f"{shown} is a symbolic link loop; point the link at a real file"
        if isinstance(exc, FileNotFoundError):
            broken = " (a symbolic link to a missing file)" if file.is_symlink() else ""
            return f"there is no file {shown}{broken} (urdf.file is relative to the description)"
        return f"cannot use {shown}: {exc.strerror}"
    except ValueError:  # a NUL in the name
        return f"cannot use {shown}: the name contains a NUL character"
    if stat.S_ISDIR(mode):
        return f"{shown} is a directory; give the .urdf or .xacro file inside it"
    if not stat.S_ISREG(mode):
        return f"{shown} is not a regular file (a FIFO, socket or device); give a URDF file"
    if not os.access(file, os.R_OK):
        return f"{shown} is not readable (permission denied); fix its permissions"
    return None


@contextlib.contextmanager
def paused_gc() -> Iterator[None]:
    """No cyclic garbage collection inside: building a large XML tree allocates objects that
    all stay alive, and every collection would traverse all of them (a third of the time of
    a 20 MB URDF). The trees built inside are freed explicitly or are not cyclic."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def expand(file: Path, args: Mapping[str, str], packages: Mapping[str, Path]) -> Expanded:
    """The URDF XML text of `file`, expanded with xacro and `args` when it is a .xacro file
    or holds xacro markup (`needs_xacro`), whatever its name."""
    problem = _file_problem(file)
    if problem is not None:
        raise UrdfLoadError(problem)
    if file.suffix != ".xacro":
        try:
            text = file.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise UrdfLoadError(f"cannot read {printable(display_path(file))}: "
                                f"{printable(str(exc))}") from exc
        if not needs_xacro(text):
            return Expanded(text, UrdfSource(file))
    text, read = _run_xacro(file, args, packages)
    return Expanded(text, UrdfSource(file, keep_expansion(file, args, text), read))


def _run_xacro(file: Path, args: Mapping[str, str], packages: Mapping[str, Path]) \
        -> tuple[str, tuple[Path, ...]]:
    """The expanded text and every file xacro read (`file` first)."""
    import xacro

    stderr = io.StringIO()
    cwd = os.getcwd()
    try:
        xacro.all_includes = []
        with _xacro_find(packages), contextlib.redirect_stderr(stderr), paused_gc():
            doc = xacro.process_file(str(file), mappings=dict(args))
            _drop_comments(doc)
            # xacro's own output format: one element per line, so diagnostics name lines.
            text = str(doc.toprettyxml(indent="  "))
            doc.unlink()  # minidom trees are cyclic: free them now, not at the next GC pass
        included = (Path(f) for f in xacro.all_includes)
        return text, tuple(dict.fromkeys((file, *included)))
    except Exception as exc:  # xacro raises many types (XacroException, ExpatError, NameError...)
        where = ""
        stack = [f for f in (xacro.filestack or []) if f]
        if stack and Path(stack[-1]) != file:
            where = f" (in {display_path(Path(stack[-1]))})"
        raise UrdfLoadError(f"xacro failed: {printable(_xacro_detail(exc))}"
                            f"{printable(where)}", _xacro_where(exc, stack or [str(file)])) \
            from exc
    finally:
        os.chdir(cwd)


_COMMENT = re.compile(r"<!--.*?-->", re.DOTALL)
_UNDEFINED = re.compile(r"""(?:name|property|argument|macro) ["']([\w:.-]+)["']""")


def _xacro_where(exc: BaseException, stack: list[str]) -> tuple[Path, Mark] | None:
    """Where in the xacro sources a failure is: expat's position for malformed XML, else the
    first `${...}`/`$(...)` or macro call naming the undefined name the message quotes."""
    from xml.parsers.expat import ExpatError

    inner: BaseException | None = exc
    while inner is not None and not isinstance(inner, ExpatError):
        inner = getattr(inner, "exc", None) or inner.__cause__ or inner.__context__
    file = Path(stack[-1])
    if isinstance(inner, ExpatError):
        return file, _clamped(file, Mark(inner.lineno, inner.offset + 1))
    named = _UNDEFINED.search(_xacro_detail(exc))
    if named is None:
        return None
    name = re.escape(named.group(1).removeprefix("xacro:"))
    use = re.compile(rf"\$[{{(][^}})]*\b{name}\b|<xacro:{name}\b")
    for path in dict.fromkeys([file, *map(Path, stack)]):
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            continue
        text = _COMMENT.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text)  # keep offsets
        found = use.search(text)
        if found is not None:
            before = text[: found.start()]
            return path, Mark(before.count("\n") + 1, found.start() - (before.rfind("\n") + 1) + 1)
    return None


def _clamped(file: Path, mark: Mark) -> Mark:
    """`mark` moved onto the last line when expat reports the end of the file past it."""
    try:
        lines = file.read_text(encoding="utf-8", errors="replace").splitlines() or [""]
    except OSError:
        return mark
    if mark.line <= len(lines):
        return mark
    return Mark(len(lines), len(lines[-1]) + 1)


def keep_expansion(file: Path, args: Mapping[str, str], text: str) -> Path | None:
    """Write the xacro expansion of `file` where the user can open it (diagnostics name its
    lines): one file per xacro file and arguments, replaced atomically. None when the cache
    cannot be written (diagnostics then fall back to the xacro file)."""
    key = hashlib.sha256(repr((str(file.resolve()), sorted(args.items()))).encode()).hexdigest()
    stem = re.sub(r"[^A-Za-z0-9_.-]", "_", file.name.removesuffix(".xacro"))[:80]
    directory = cache_dir("expanded")
    if directory is None or not room_made(directory, EXPANSIONS):
        return None
    target = directory / f"{stem}-{key[:12]}.urdf"
    try:
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=".tmp-")
        with os.fdopen(fd, "w", encoding="utf-8") as out:
            out.write(text)
        os.replace(tmp, target)
    except OSError:
        return None
    return target


def _drop_comments(node: Any) -> None:
    """Remove the comments of a DOM tree. They mean nothing in a URDF, and xacro adds one
    quoting the file's path, which minidom writes out verbatim even when the path holds
    characters XML cannot carry (a directory named with a control character)."""
    for child in list(node.childNodes):
        if child.nodeType == child.COMMENT_NODE:
            node.removeChild(child)
        else:
            _drop_comments(child)


def _xacro_detail(exc: BaseException) -> str:
    """The cause of a xacro failure on one line, without the text xacro's wrappers repeat."""
    from xacro import XacroException

    if not isinstance(exc, XacroException):
        return " ".join(str(exc).split()) or type(exc).__name__
    msg = str(exc.args[0]) if exc.args and exc.args[0] is not None else ""
    inner = exc.exc
    parts = []
    # `$(...)` failures are wrapped as "<class ...>: <inner message>"; the inner one suffices.
    if msg and not (inner is not None and msg.startswith("<class ")):
        parts.append(msg)
    if isinstance(inner, OSError) and inner.filename:
        # A missing include: xacro's message repeats the error with an absolute path.
        parts = [f"{inner.strerror}: {display_path(Path(inner.filename))}"]
    elif inner is not None:
        parts.append(_xacro_detail(inner))
    # "when evaluating expression '...'" locates a Python error; after xacro.fatal it only
    # repeats the expression whose message was already given.
    if exc.suffix and not isinstance(inner, XacroException):
        parts.append(str(exc.suffix))
    return " ".join(" ".join(parts).split()) or type(exc).__name__
