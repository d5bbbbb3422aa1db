"""output.write by batches of folders: one sync per batch (none per file), nothing written
when any folder of any batch is refused, nothing flushed when nothing changed."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from generator.render import output
from generator.render.output import MANIFEST, OutputError, OutputSet


@pytest.fixture
def syncs(monkeypatch: pytest.MonkeyPatch) -> dict[str, int]:
    count = {"sync": 0, "fsync": 0}
    real_sync, real_fsync = os.sync, os.fsync

    def sync() -> None:
        count["sync"] += 1
        real_sync()

    def fsync(fd: int) -> None:
        count["fsync"] += 1
        real_fsync(fd)

    monkeypatch.setattr(os, "sync", sync)
    monkeypatch.setattr(os, "fsync", fsync)
    return count


def sets(n: int, text: str = "a") -> list[OutputSet]:
    return [OutputSet(f"robot{i}", {"x.txt": f"{text}{i}\n".encode(), "sub/y.txt": b"y\n"},
                      {"tool": "t"}) for i in range(n)]


def test_one_sync_per_batch(tmp_path: Path, syncs: dict[str, int],
                            monkeypatch: pytest.MonkeyPatch) -> None:
    report = output.write(tmp_path, sets(3))
    assert syncs == {"sync": 1, "fsync": 0}
    assert list(report.written) == [f"robot{i}/{rel}" for i in range(3)
                                    for rel in ("sub/y.txt", "x.txt")]
    assert len(report.written) == 6
    assert report.written.by_folder() == {"robot0": 2, "robot1": 2, "robot2": 2}
    assert (tmp_path / "robot2" / "x.txt").read_bytes() == b"a2\n"
    monkeypatch.setattr(output, "BATCH", 2)
    output.write(tmp_path, sets(5, "b"))
    assert syncs == {"sync": 1 + 3, "fsync": 0}  # batches of 2, 2 and 1 folders
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"robot{i}" for i in range(5)]


def test_nothing_changed_nothing_flushed(tmp_path: Path, syncs: dict[str, int]) -> None:
    output.write(tmp_path, sets(2))
    syncs["sync"] = 0
    report = output.write(tmp_path, sets(2))
    assert syncs["sync"] == 0 and report.written == [] and len(report.unchanged) == 4


def test_a_refused_folder_in_a_later_batch_writes_nothing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(output, "BATCH", 1)
    (tmp_path / "robot2").mkdir(parents=True)
    (tmp_path / "robot2" / "x.txt").write_text("mine\n", encoding="utf-8")
    with pytest.raises(OutputError, match="did not generate it"):
        output.write(tmp_path, sets(3))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot2"]
    assert not (tmp_path / "robot2" / MANIFEST).exists()
