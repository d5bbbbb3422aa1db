"""sha256 digests of files, remembered between runs by what `stat` says of each file.

A check of an unchanged fleet would otherwise read and hash every output, every input and
every file of the tool just to learn that nothing changed. As in git's index, an entry maps a
file's (device, inode, size, mtime, ctime) to the digest of its bytes: any write to a file
sets its ctime to the present (no tool can set it back), and a file put in its place has
another inode. An entry is recorded only for a file whose stamps were already older than
RACY_NS when it was looked at, so a write in the same clock tick as the look cannot hide
behind an equal stamp (filesystems stamping whole seconds get RACY_COARSE_NS). A record that
cannot be read or does not match means only: read and hash.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import stat
import tempfile
import time
from pathlib import Path

from generator.base.resources import cache_dir, room_made

RACY_NS = 100_000_000  # far above a kernel's timestamp tick (1-10 ms)
RACY_COARSE_NS = 2_000_000_000  # FAT stamps in 2 s steps
RECORDS = 4096  # record files kept (one per output folder, one for the tool)
_FORMAT = 1
# O_NONBLOCK: a FIFO opens without waiting for a writer (and is then refused as not regular)
_OPEN = os.O_RDONLY | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NONBLOCK", 0)
_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)


def _now() -> int:
    return time.time_ns()


def _stamp(st: os.stat_result) -> list[int]:
    return [st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns]


def _settled(st: os.stat_result, now_ns: int) -> bool:
    """True when no write can still get the stamps `st` shows (see the module's note)."""
    latest = max(st.st_mtime_ns, st.st_ctime_ns)
    coarse = st.st_mtime_ns % 1_000_000_000 == 0 and st.st_ctime_ns % 1_000_000_000 == 0
    return latest < now_ns - (RACY_COARSE_NS if coarse else RACY_NS)


def read_regular(path: str | os.PathLike[str], follow: bool = False) \
        -> tuple[os.stat_result, bytes] | None:
    """(stat, bytes) of the regular file `path` (not through a symbolic link at its end
    unless `follow`) from one open, None for anything else or when it cannot be read."""
    try:
        fd = os.open(path, _OPEN | (0 if follow else _NOFOLLOW))
    except OSError:
        return None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            return None
        chunks = []
        while chunk := os.read(fd, 1 << 20):
            chunks.append(chunk)
        return st, b"".join(chunks)
    except OSError:
        return None
    finally:
        os.close(fd)


class HashMemo:
    """The digests of the files one record covers; `save` keeps those looked up this run."""

    def __init__(self, name: str) -> None:
        directory = cache_dir("hashes")
        self.record: str | None = None if directory is None else \
            os.path.join(directory, hashlib.sha256(name.encode()).hexdigest()[:32] + ".json")
        self._old = self._load()
        self._seen: dict[str, list[object]] = {}
        self._changed = False

    def _load(self) -> dict[str, list[object]]:
        if self.record is None:
            return {}
        try:
            with open(self.record, encoding="utf-8") as f:
                data = json.load(f)
        except (OSError, ValueError, RecursionError):
            return {}
        entries = data.get("entries") if isinstance(data, dict) and \
            data.get("format") == _FORMAT else None
        return entries if isinstance(entries, dict) else {}

    def digest(self, path: str, follow: bool = True) -> str | None:
        """sha256 (hex) of the regular file at `path` (not through a symbolic link at its
        end unless `follow`); None when there is none or it cannot be read."""
        try:
            st = os.stat(path) if follow else os.lstat(path)
        except (OSError, ValueError):
            return None
        if not stat.S_ISREG(st.st_mode):
            return None
        known = self._old.get(path)
        if isinstance(known, list) and len(known) == 6 and known[:5] == _stamp(st) and \
                isinstance(known[5], str):
            self._seen[path] = known
            return known[5]
        found = read_regular(path, follow)
        if found is None:
            return None
        st, content = found
        digest = hashlib.sha256(content).hexdigest()
        if _settled(st, _now()):
            self._seen[path] = [*_stamp(st), digest]
            self._changed = True
        return digest

    def save(self) -> None:
        """Write the record (atomically) when it changed: entries looked up this run only,
        so it stays the size of what it covers."""
        if self.record is None or not (self._changed or self._seen.keys() != self._old.keys()):
            return
        head = os.path.dirname(self.record)
        if not room_made(Path(head), RECORDS):
            return
        try:
            fd, tmp = tempfile.mkstemp(dir=head, prefix=".tmp-")
        except OSError:
            return
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as out:
                json.dump({"format": _FORMAT, "entries": self._seen}, out)
            os.replace(tmp, self.record)
        except OSError:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            return
        self._old, self._changed = dict(self._seen), False
