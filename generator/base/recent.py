"""A bounded map that forgets its least recently used entry first.

What a run over a fleet keeps of what its variants share (the checks and facts of URDF
elements, the kinematics functions and views of a row structure, the Pinocchio Data lent to
models of one structure) must not grow with the fleet: each such cache is one `Recent` with
the number of entries it may hold.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

K = TypeVar("K", bound=Hashable)
V = TypeVar("V")
_MISSING = object()


class Recent(Generic[K, V]):
    """At most `limit` entries; `get` and `put` make an entry the most recently used."""

    __slots__ = ("_entries", "limit")

    def __init__(self, limit: int) -> None:
        assert limit > 0
        self.limit = limit
        self._entries: dict[K, V] = {}  # insertion order = use order, oldest first

    def get(self, key: K) -> V | None:
        value = self._entries.pop(key, _MISSING)
        if value is _MISSING:
            return None
        self._entries[key] = value  # type: ignore[assignment]
        return value  # type: ignore[return-value]

    def put(self, key: K, value: V) -> V:
        self._entries.pop(key, None)
        while len(self._entries) >= self.limit:
            del self._entries[next(iter(self._entries))]
        self._entries[key] = value
        return value

    def take(self, key: K) -> V | None:
        """The entry of `key`, removed (a pool lends it out: nobody else may get it)."""
        value = self._entries.pop(key, _MISSING)
        return None if value is _MISSING else value  # type: ignore[return-value]

    def kept(self, key: K, make: Callable[[], V]) -> V:
        """The entry of `key`, made (and kept) when there is none."""
        found = self.get(key)
        return self.put(key, make()) if found is None else found

    def values(self) -> list[V]:
        """The entries, least recently used first."""
        return list(self._entries.values())

    def __len__(self) -> int:
        return len(self._entries)

    def __contains__(self, key: object) -> bool:
        return key in self._entries

    def clear(self) -> None:
        self._entries.clear()
