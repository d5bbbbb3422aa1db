"""The URDF XML with the source position of every element, and problems located in it.

ElementTree keeps no line numbers, so the tree is built from expat's events, recording where
each element starts as expat's byte offset into the UTF-8 text; a line and column are worked
out of it only for an element that is marked (the line index is built once, on the first
one), so a large valid URDF costs one pass. Attribute columns are found in the text only when
a problem is reported.
"""

from __future__ import annotations

import bisect
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any
from xml.parsers import expat

from generator.base.diagnostics import Mark, Severity
from generator.base.errors import MulinexError


@dataclass(frozen=True)
class UrdfProblem:
    """A problem at a position of the URDF text, with a dotted path such as
    `link[base_link].inertial.mass.value`."""

    mark: Mark
    path: str
    message: str
    severity: Severity = Severity.ERROR
    element: str = ""  # `link base_link` / `joint j1`: the named element it belongs to
    attribute: tuple[str, str] | None = None  # (name, value) when about an attribute


class XmlSyntaxError(MulinexError):
    def __init__(self, mark: Mark, message: str) -> None:
        super().__init__(message)
        self.mark = mark


@dataclass
class UrdfXml:
    text: str
    root: ET.Element
    # Where each element's start tag begins: a byte offset into `data` (expat's
    # CurrentByteIndex).
    offsets: dict[ET.Element, int]
    data: bytes  # `text` in UTF-8, the bytes expat read
    dtd: bool = False  # the text has a document type declaration (<!DOCTYPE ...>)
    # Offsets not yet in `offsets`: (start, ((element, offset from start), ...)) of subtrees
    # put in the tree whole (urdf_elements); added on the first mark that misses.
    pending: list[tuple[int, tuple[tuple[ET.Element, int], ...]]] = \
        field(default_factory=list, repr=False)
    _lines: list[int] = field(default_factory=list, repr=False)
    _breaks: list[int] = field(default_factory=list, repr=False)

    def mark(self, elem: ET.Element, attribute: str | None = None) -> Mark:
        """Where `elem` starts, or where its `attribute` is written."""
        offset = self.offset(elem)
        at = Mark(1, 1) if offset is None else self._position(offset)
        if attribute is None:
            return at
        if not self._lines:
            self._lines = [0, *(m.end() for m in re.finditer("\n", self.text))]
        start = self._lines[at.line - 1] + at.column - 1 if at.line <= len(self._lines) else 0
        end = self.text.find(">", start)
        found = re.compile(rf"\s{re.escape(attribute)}\s*=").search(
            self.text, start, end if end >= 0 else len(self.text))
        if found is None:
            return at
        offset = found.start() + 1
        line = bisect.bisect_right(self._lines, offset)
        return Mark(line, offset - self._lines[line - 1] + 1)

    def offset(self, elem: ET.Element) -> int | None:
        """Where `elem`'s start tag begins in `data` (None for an element not of the tree)."""
        offset = self.offsets.get(elem)
        if offset is None and self.pending:
            for start, inside in self.pending:
                self.offsets.update((e, start + at) for e, at in inside)
            self.pending.clear()
            offset = self.offsets.get(elem)
        return offset

    def _position(self, offset: int) -> Mark:
        if not self._breaks:
            self._breaks = _line_starts(self.data)
        return _position(self.data, self._breaks, len(self.data) == len(self.text), offset)


def _position(data: bytes, breaks: list[int], ascii: bool, offset: int) -> Mark:
    """The line and column expat reports at byte `offset` of `data`, whose lines start at
    `breaks` (the column counts characters; `ascii`: each is one byte)."""
    line = bisect.bisect_right(breaks, offset)
    start = breaks[line - 1]
    column = offset - start if ascii else len(data[start:offset].decode("utf-8"))
    return Mark(line, column + 1)


class Marks(Mapping[str, Mark]):
    """`{key: doc.mark(elem)}` of (key, element) pairs (a later pair of a key wins): where
    each element starts is taken now, its line and column worked out when first asked for (a
    valid URDF's are rarely read). It keeps neither the tree nor the text: the line starts as
    a numpy array (and the bytes only when a character is longer than one)."""

    def __init__(self, doc: UrdfXml, pairs: Iterator[tuple[str, ET.Element]]) -> None:
        self._offsets = {key: doc.offset(elem) for key, elem in pairs}
        self._ascii = len(doc.data) == len(doc.text)
        self._data = b"" if self._ascii else doc.data
        self._breaks = _line_array(doc.data)
        self._marks: dict[str, Mark] = {}

    def __getitem__(self, key: str) -> Mark:
        found = self._marks.get(key)
        if found is None:
            offset = self._offsets[key]
            if offset is None:
                found = Mark(1, 1)
            else:
                line = int(self._breaks.searchsorted(offset, side="right"))
                start = int(self._breaks[line - 1])
                column = offset - start if self._ascii else \
                    len(self._data[start:offset].decode("utf-8"))
                found = Mark(line, column + 1)
            self._marks[key] = found
        return found

    def __iter__(self) -> Iterator[str]:
        return iter(self._offsets)

    def __len__(self) -> int:
        return len(self._offsets)


def _line_array(data: bytes) -> Any:
    """The offset of every line of `data` as expat counts lines: "\r\n", "\r" and "\n" each
    end one (a numpy array, found by numpy: a URDF has thousands of lines)."""
    import numpy as np  # here: the CLI imports this module, a check of unchanged robots never

    byte = np.frombuffer(data, dtype=np.uint8)
    ends = byte == ord("\n")
    lone_cr = byte == ord("\r")
    lone_cr[:-1] &= ~ends[1:]
    return np.concatenate(([0], np.flatnonzero(ends | lone_cr) + 1))


def _line_starts(data: bytes) -> list[int]:
    """_line_array as a list."""
    return [int(x) for x in _line_array(data).tolist()]


def parse(text: str) -> UrdfXml:
    """The element tree of `text`; XmlSyntaxError at expat's position when not well-formed.
    Comments and processing instructions are dropped (they are not the model)."""
    builder = ET.TreeBuilder()
    offsets: dict[ET.Element, int] = {}
    parser = expat.ParserCreate()
    parser.buffer_text = True
    parser.ordered_attributes = False
    begin = builder.start
    dtd = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        offsets[begin(tag, attrs)] = parser.CurrentByteIndex

    def doctype(*_: object) -> None:
        dtd.append(True)

    def refuse_entity(*_: object) -> None:
        raise XmlSyntaxError(Mark(parser.CurrentLineNumber, parser.CurrentColumnNumber + 1),
                             "the URDF declares an XML entity; write the text out instead")

    parser.StartElementHandler = start
    parser.EndElementHandler = builder.end
    parser.CharacterDataHandler = builder.data
    parser.EntityDeclHandler = refuse_entity
    parser.StartDoctypeDeclHandler = doctype
    try:
        parser.Parse(text, True)
    except expat.ExpatError as exc:
        message = expat.ErrorString(exc.code) if exc.code is not None else str(exc)
        raise XmlSyntaxError(Mark(exc.lineno, exc.offset + 1), message) from exc
    root = builder.close()
    return UrdfXml(text, root, offsets, text.encode("utf-8"), bool(dtd))
