"""base/hash_memo.py: a file's digest is taken from the record only while stat shows the very
file it was computed from; anything else is read and hashed again."""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

import pytest

from generator.base import hash_memo
from generator.base.hash_memo import HashMemo

SETTLE_NS = 20_000_000  # RACY_NS in these tests; each waits 2.5 times that before a look


@pytest.fixture(autouse=True)
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("MULINEX_GEN_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(hash_memo, "RACY_NS", SETTLE_NS)
    return tmp_path / "cache"


def settle() -> None:
    time.sleep(2.5 * SETTLE_NS / 1e9)


def never_read(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(path: str, follow: bool) -> None:
        raise AssertionError(f"read {path}")

    monkeypatch.setattr(hash_memo, "read_regular", refuse)


def remembered(file: Path) -> HashMemo:
    """A record of `file`, once it has settled."""
    settle()
    memo = HashMemo("folder x")
    memo.digest(str(file))
    memo.save()
    return memo


def recorded(memo: HashMemo) -> dict[str, list[object]]:
    assert memo.record is not None
    entries = json.loads(Path(memo.record).read_text(encoding="utf-8"))["entries"]
    assert isinstance(entries, dict)
    return entries


def test_a_settled_file_is_hashed_once_then_taken_from_the_record(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    file = tmp_path / "a.txt"
    file.write_bytes(b"wheel radius 0.05\n")
    settle()
    memo = HashMemo("folder x")
    assert memo.digest(str(file)) == hashlib.sha256(b"wheel radius 0.05\n").hexdigest()
    memo.save()
    never_read(monkeypatch)
    again = HashMemo("folder x")
    assert again.digest(str(file)) == hashlib.sha256(b"wheel radius 0.05\n").hexdigest()


def test_a_file_written_just_before_the_look_is_not_recorded(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(hash_memo, "RACY_NS", 3_600 * 10**9)  # every file is "just written"
    file = tmp_path / "a.txt"
    file.write_bytes(b"x")
    memo = HashMemo("folder x")
    assert memo.digest(str(file)) == hashlib.sha256(b"x").hexdigest()
    memo.save()
    assert memo.record is not None and not Path(memo.record).exists()


def test_an_edit_that_keeps_size_and_mtime_is_seen(tmp_path: Path) -> None:
    """The ctime moves with every write and cannot be set back: restoring the mtime (as a
    copy with -p or `touch -d` would) does not hide an edit."""
    file = tmp_path / "a.txt"
    file.write_bytes(b"radius 0.05")
    remembered(file)
    before = file.stat()
    file.write_bytes(b"radius 0.06")
    os.utime(file, ns=(before.st_atime_ns, before.st_mtime_ns))
    assert file.stat().st_size == before.st_size
    assert HashMemo("folder x").digest(str(file)) == hashlib.sha256(b"radius 0.06").hexdigest()


def test_a_file_put_in_its_place_is_read_again(tmp_path: Path) -> None:
    file = tmp_path / "a.txt"
    file.write_bytes(b"old")
    remembered(file)
    (tmp_path / "b.txt").write_bytes(b"new")
    os.replace(tmp_path / "b.txt", file)
    assert HashMemo("folder x").digest(str(file)) == hashlib.sha256(b"new").hexdigest()


def test_links_directories_and_missing_files(tmp_path: Path) -> None:
    target = tmp_path / "target.txt"
    target.write_bytes(b"bytes")
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    memo = HashMemo("folder x")
    assert memo.digest(str(link), follow=False) is None
    assert memo.digest(str(link)) == hashlib.sha256(b"bytes").hexdigest()
    assert memo.digest(str(tmp_path)) is None
    assert memo.digest(str(tmp_path / "missing")) is None
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)  # opened without waiting for a writer, then refused
    assert memo.digest(str(fifo)) is None and hash_memo.read_regular(fifo, follow=True) is None
    assert hash_memo.read_regular(link) is None
    assert hash_memo.read_regular(link, follow=True) is not None


def test_the_record_keeps_only_the_files_looked_up_in_the_last_run(tmp_path: Path) -> None:
    for name in ("a", "b"):
        (tmp_path / name).write_bytes(name.encode())
    settle()
    memo = HashMemo("folder x")
    memo.digest(str(tmp_path / "a"))
    memo.digest(str(tmp_path / "b"))
    memo.save()
    assert sorted(recorded(memo)) == [str(tmp_path / "a"), str(tmp_path / "b")]
    later = HashMemo("folder x")
    later.digest(str(tmp_path / "a"))
    later.save()
    assert sorted(recorded(later)) == [str(tmp_path / "a")]


@pytest.mark.parametrize("content", ["not json", '{"format": 99, "entries": {}}', "[1, 2]",
                                     '{"format": 1, "entries": {"PATH": [1, 2, 3]}}'])
def test_a_damaged_or_foreign_record_only_means_read_and_hash(
        tmp_path: Path, content: str) -> None:
    file = tmp_path / "a.txt"
    file.write_bytes(b"content")
    memo = HashMemo("folder x")
    assert memo.record is not None
    Path(memo.record).parent.mkdir(parents=True, exist_ok=True)
    Path(memo.record).write_text(content.replace("PATH", str(file)), encoding="utf-8")
    assert HashMemo("folder x").digest(str(file)) == hashlib.sha256(b"content").hexdigest()


def test_records_are_per_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    file = tmp_path / "a.txt"
    file.write_bytes(b"content")
    remembered(file)
    reads: list[str] = []
    real = hash_memo.read_regular

    def counting(path: str, follow: bool) -> tuple[os.stat_result, bytes] | None:
        reads.append(path)
        return real(path, follow)

    monkeypatch.setattr(hash_memo, "read_regular", counting)
    HashMemo("folder y").digest(str(file))
    assert reads == [str(file)]
