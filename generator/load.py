"""Stage 1 — load: the description YAML with source marks, and the URDF text behind it.

YAML is *composed* (never constructed) with PyYAML's safe composer, then converted to
plain Python values by hand so that every value keeps its line and column, duplicate keys
are reported with both lines, tags that would build objects are refused, and alias
expansion is bounded. xacro is the real `xacro` package; `$(find pkg)` is resolved through
the description's `urdf.packages`, so no ROS installation is needed.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from generator.diagnostics import Diagnostic, Mark

PathKey = tuple[str | int, ...]

# Bounds that keep hostile input cheap: alias bombs and pathological nesting.
MAX_NODES = 50_000
MAX_DEPTH = 64
MAX_FILE_BYTES = 1_000_000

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


class UsageError(Exception):
    """A problem with how the tool was called (exit code 2), not with a description."""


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
            if isinstance(part, int) and isinstance(node, list) and -len(node) <= part < len(node):
                node = node[part]
            elif isinstance(part, str) and isinstance(node, dict) and part in node:
                node = node[part]
            else:
                return default
        return node


def dotted(path: PathKey) -> str:
    """`('homing', 'joints', 'LF_HFE', 'qf')` -> `homing.joints.LF_HFE.qf`; lists as `[i]`."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + part
    return out


def _mark(node: yaml.Node) -> Mark:
    return Mark(node.start_mark.line + 1, node.start_mark.column + 1)


class _Converter:
    """Turns a composed node graph into plain values, recording marks and problems."""

    def __init__(self, file: Path) -> None:
        self.file = file
        self.marks: dict[PathKey, Mark] = {}
        self.key_marks: dict[PathKey, Mark] = {}
        self.diagnostics: list[Diagnostic] = []
        self.nodes = 0
        self.stopped = False

    def error(self, node: yaml.Node, path: PathKey, message: str) -> None:
        self.diagnostics.append(Diagnostic(self.file, _mark(node), dotted(path), message))

    def convert(self, node: yaml.Node, path: PathKey, depth: int) -> Any:
        self.nodes += 1
        if self.stopped:
            return None
        if self.nodes > MAX_NODES:
            self.stopped = True
            self.error(node, path, f"the document expands to more than {MAX_NODES} values "
                       "(anchors/aliases); write the values out or simplify the aliases")
            return None
        if depth > MAX_DEPTH:
            self.stopped = True
            self.error(node, path, f"nesting is deeper than {MAX_DEPTH} levels; "
                       "a robot description is never this deep")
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
        self.error(node, path, f"the YAML tag {node.tag!r} is not allowed; "
                   "remove it (only plain YAML values are accepted)")
        return False

    def _mapping(self, node: yaml.MappingNode, path: PathKey, depth: int) -> Any:
        if not self._tag_ok(node, path, "map"):
            return None
        out: dict[str, Any] = {}
        first_line: dict[str, int] = {}
        for key_node, value_node in self._merged_pairs(node, path):
            if not isinstance(key_node, yaml.ScalarNode):
                self.error(key_node, path, "a key must be a plain name, not a list or mapping")
                continue
            # Keys are names: take their text, so `1:` or `on:` stay the names they look like.
            key = str(key_node.value)
            child = (*path, key)
            if key in first_line:
                self.error(key_node, child, f"duplicate key {key!r} (first defined at line "
                           f"{first_line[key]}, again at line {_mark(key_node).line}); "
                           "keep one of them")
                continue
            first_line[key] = _mark(key_node).line
            self.key_marks[child] = _mark(key_node)
            out[key] = self.convert(value_node, child, depth + 1)
        return out

    def _merged_pairs(
        self, node: yaml.MappingNode, path: PathKey
    ) -> Iterator[tuple[yaml.Node, yaml.Node]]:
        """Expand YAML merge keys (`<<: *defaults`), explicit keys winning over merged ones."""
        explicit = [(k, v) for k, v in node.value if k.tag != f"{_TAG}merge"]
        names = {k.value for k, _ in explicit if isinstance(k, yaml.ScalarNode)}
        for key_node, value_node in node.value:
            if key_node.tag != f"{_TAG}merge":
                continue
            sources = value_node.value if isinstance(value_node, yaml.SequenceNode) else [value_node]
            for source in sources:
                if not isinstance(source, yaml.MappingNode):
                    self.error(source, path, "a merge key `<<` needs a mapping (or a list of them)")
                    continue
                for k, v in source.value:
                    self.nodes += 1
                    if isinstance(k, yaml.ScalarNode) and k.value not in names:
                        names.add(k.value)
                        yield k, v
        yield from explicit

    def _sequence(self, node: yaml.SequenceNode, path: PathKey, depth: int) -> Any:
        if not self._tag_ok(node, path, "seq"):
            return None
        return [self.convert(item, (*path, i), depth + 1) for i, item in enumerate(node.value)]

    def _scalar(self, node: yaml.Node, path: PathKey) -> Any:
        if node.tag not in _SCALAR_TAGS:
            self._tag_ok(node, path, "str")
            return None
        if node.tag.endswith(("str", "timestamp")):
            return str(node.value)
        try:
            value = _CONSTRUCTOR.construct_object(node)
            _CONSTRUCTOR.constructed_objects.clear()
        except (yaml.YAMLError, ValueError, OverflowError):
            return str(node.value)
        if isinstance(value, float) and not math.isfinite(value):
            self.error(node, path, f"{node.value} is not a finite number; write a real value")
            return None
        return value


_CONSTRUCTOR = yaml.SafeLoader("")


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
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = Mark(mark.line + 1, mark.column + 1) if mark else Mark(1, 1)
        problem = exc.problem or exc.context or "invalid YAML"
        return _fail(file, where, f"YAML syntax error: {problem}; fix the YAML syntax")
    except yaml.YAMLError as exc:
        return _fail(file, Mark(1, 1), f"YAML error: {exc}; fix the YAML syntax")
    except RecursionError:
        return _fail(file, Mark(1, 1), "nesting is too deep to read; simplify the file")
    if node is None:
        return SourceDoc(file, None, {(): Mark(1, 1)}), []
    converter = _Converter(file)
    data = converter.convert(node, (), 0)
    return SourceDoc(file, data, converter.marks, converter.key_marks), converter.diagnostics


def _fail(file: Path, mark: Mark, message: str) -> tuple[SourceDoc, list[Diagnostic]]:
    return SourceDoc(file, None, {(): mark}), [Diagnostic(file, mark, "", message)]


# --------------------------------------------------------------------------- URDF / xacro


class UrdfLoadError(Exception):
    """xacro or the file system refused the robot model; the message quotes the cause."""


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
            raise sa.SubstitutionException(
                f"package {pkg!r} is not known; map it to its directory in urdf.packages "
                f"(e.g. `packages: {{{pkg}: ../{pkg}}}`)"
            ) from exc

    sa._eval_find = find
    sa._eval_dict["find"] = find
    try:
        yield
    finally:
        sa._eval_find = original
        sa._eval_dict["find"] = original


def expand_urdf(file: Path, args: Mapping[str, str], packages: Mapping[str, Path]) -> str:
    """The URDF XML text of `file`; `.xacro` files are expanded with `args`."""
    if not file.is_file():
        raise UrdfLoadError(f"file {file} does not exist")
    if file.suffix != ".xacro":
        try:
            return file.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise UrdfLoadError(f"cannot read {file}: {exc}") from exc
    import xacro

    stderr = io.StringIO()
    cwd = os.getcwd()
    try:
        with _xacro_find(packages), contextlib.redirect_stderr(stderr):
            doc = xacro.process_file(str(file), mappings=dict(args))
            return str(doc.toxml())
    except Exception as exc:  # xacro raises many types (XacroException, ExpatError, NameError...)
        where = ""
        stack = [f for f in (xacro.filestack or []) if f]
        if stack and Path(stack[-1]) != file:
            where = f" (in {stack[-1]})"
        detail = " ".join(str(exc).split()) or type(exc).__name__
        raise UrdfLoadError(f"xacro failed: {detail}{where}") from exc
    finally:
        os.chdir(cwd)
