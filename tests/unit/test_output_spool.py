"""A spooled output set (one spool file per robot, its files one after the other) gives back
exactly its files, by path and in one pass, and is written as the set in memory is; a pass
reads the spool file once, not once per file."""

from __future__ import annotations

import builtins
import os
from pathlib import Path
from typing import Any

import pytest

from generator.render import output
from generator.render.output import OutputSet

FILES = {"a.txt": b"first\n", "empty": b"", "sub/b.hpp": b"#pragma once\n" * 50,
         "sub/deep/c.bin": bytes(range(256))}


@pytest.mark.parametrize("files", [
    FILES, {}, {"only": b""},
    {"é/ü \udc80.txt": b"x\0y"},
    {"é/ü \udc80.txt": b"x\0y", "a\0b": b"y"},  # a NUL in a name: the JSON listing
], ids=["files", "none", "empty", "odd name", "NUL in a name"])
def test_a_spooled_set_gives_back_its_files(tmp_path: Path, files: dict[str, bytes]) -> None:
    made = output.spooled(tmp_path, OutputSet("robot0", files, {"tool": "t"}))
    assert list(made.files) == list(files) and len(made.files) == len(files)
    assert dict(made.files.items()) == files
    assert {rel: made.files[rel] for rel in files} == files
    with pytest.raises(KeyError):
        made.files["missing"]


def test_one_pass_reads_the_spool_file_once(tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    made = output.spooled(tmp_path, OutputSet("robot0", FILES))
    opened: list[str] = []
    real = builtins.open

    def counting(file: Any, *args: Any, **kwargs: Any) -> Any:
        opened.append(str(file))
        return real(file, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", counting)
    assert dict(made.files.items()) == FILES
    assert len(opened) == 1


def _three_robots(tmp_path: Path) -> tuple[Path, list[OutputSet]]:
    """An empty spool folder, and three robots' sets, written from memory to tmp/memory."""
    spool = tmp_path / "spool"
    spool.mkdir()
    sets = [OutputSet(f"robot{i}", {**FILES, "a.txt": f"{i}\n".encode()}, {"tool": "t"})
            for i in range(3)]
    output.write(tmp_path / "memory", sets)
    return spool, sets


def test_a_spooled_set_is_written_as_the_set_in_memory(tmp_path: Path) -> None:
    spool, sets = _three_robots(tmp_path)
    output.write(tmp_path / "spooled", [output.spooled(spool, s) for s in sets])
    (tmp_path / "spooled" / "robot1" / "a.txt").write_bytes(b"edited\n")  # rewritten below
    output.write(tmp_path / "spooled", [output.spooled(spool, s) for s in sets])

    def tree(root: Path) -> dict[str, bytes]:
        return {p.relative_to(root).as_posix(): p.read_bytes()
                for p in sorted(root.rglob("*")) if p.is_file()}

    assert tree(tmp_path / "spooled") == tree(tmp_path / "memory")


def test_a_consuming_write_removes_each_spool_file_and_nothing_else(tmp_path: Path) -> None:
    spool, sets = _three_robots(tmp_path)
    spooled = [output.spooled(spool, s) for s in sets]
    assert len(list(spool.iterdir())) == 3
    output.write(tmp_path / "out", spooled[:2])
    on_disk = output.SpooledFiles.of_files(
        {rel: str(tmp_path / "out" / "robot0" / rel) for rel in FILES},
        {rel: output.sha256((tmp_path / "out" / "robot0" / rel).read_bytes()) for rel in FILES})
    again = [OutputSet("robot0", on_disk, {"tool": "t"}), *spooled[1:]]
    output.write(tmp_path / "out", again, consume=True)
    assert len(list(spool.iterdir())) == 1  # robot1's (written twice) and robot2's gone
    assert dict(spooled[0].files.items()) == {**FILES, "a.txt": b"0\n"}  # not written
    assert [len(s.files) for s in again] == [4, 4, 4] and list(again[2].files) == list(FILES)
    for name in ("memory", "out"):  # robot0's files, which its set was read from, are kept
        assert sorted(p.relative_to(tmp_path / name).as_posix()
                      for p in (tmp_path / name).rglob("*") if p.is_file()) == sorted(
            f"robot{i}/{rel}" for i in range(3) for rel in [*FILES, output.MANIFEST])
    assert all((tmp_path / "out" / p.relative_to(tmp_path / "memory")).read_bytes()
               == p.read_bytes() for p in (tmp_path / "memory").rglob("*") if p.is_file())
    with pytest.raises(FileNotFoundError):
        dict(spooled[1].files.items())


def test_a_spool_file_is_whole_when_written_in_parts(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    real = os.writev
    calls: list[int] = []

    def short(fd: int, buffers: list[Any]) -> int:  # at most 2 buffers, 7 bytes per call
        calls.append(len(buffers))
        taken, left = [], 7
        for b in buffers[:2]:
            taken.append(b[:left])
            left -= len(taken[-1])
        return real(fd, taken)

    monkeypatch.setattr(output, "_IOV", 3)
    monkeypatch.setattr(os, "writev", short)
    made = output.spooled(tmp_path, OutputSet("robot0", FILES))
    assert dict(made.files.items()) == FILES
    assert max(calls) == 3 and len(calls) == -(-sum(map(len, FILES.values())) // 7)
