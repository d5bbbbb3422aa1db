"""A bounded in-process memo: what a stage computed for one robot, kept for the next robots
of the same run (a fleet's variants share most of it), with at most a fixed number of entries
so that memory stays flat however many robots one process renders. The least recently used
entry goes first. The key must hold everything the value depends on: a changed input is then
another key, never a stale value.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import Generic, TypeVar

K = TypeVar("K", bound=Hashable)
V = TypeVar("V")


class Memo(Generic[K, V]):
    """At most `size` entries (key -> value); beyond that the least recently used goes."""

    def __init__(self, size: int) -> None:
        if size < 1:
            raise ValueError("a memo holds at least one entry")
        self.size = size
        self._entries: dict[K, V] = {}

    def get(self, key: K) -> V | None:
        """The value kept for `key` (None when there is none), now the most recently used."""
        entries = self._entries
        if key not in entries:
            return None
        value = entries.pop(key)
        entries[key] = value  # dicts keep insertion order: the end is the newest
        return value

    def put(self, key: K, value: V) -> None:
        entries = self._entries
        entries.pop(key, None)
        entries[key] = value
        while len(entries) > self.size:
            del entries[next(iter(entries))]

    def clear(self) -> None:
        self._entries.clear()

    def __len__(self) -> int:
        return len(self._entries)
