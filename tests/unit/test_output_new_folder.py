"""output.write puts a folder that does not exist yet in place whole: written in a temporary
sibling `.<name>.<8 characters>.tmp`, flushed with the batch, then one rename. A run killed
before the rename leaves no folder, only the sibling, which the next run removes; a failure
while writing it removes it at once."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from generator.render import output
from generator.render.output import MANIFEST, OutputSet


def robot(name: str = "robot0", text: str = "a") -> OutputSet:
    return OutputSet(name, {"x.txt": f"{text}\n".encode(), "sub/deep/y.txt": b"y\n"},
                     {"tool": "t"})


def tree(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes()
            for p in sorted(root.rglob("*")) if p.is_file()}


def test_a_new_folder_is_what_writing_file_by_file_gives(tmp_path: Path) -> None:
    """The same bytes, manifest and modes as an existing folder written file by file."""
    new, old = tmp_path / "new", tmp_path / "old"
    report = output.write(new, [robot()])
    (old / "robot0").mkdir(parents=True)  # exists: the file-by-file path
    output.write(old, [robot()])
    assert tree(new) == tree(old)
    assert sorted(tree(new)) == [f"robot0/{MANIFEST}", "robot0/sub/deep/y.txt", "robot0/x.txt"]
    assert json.loads(tree(new)[f"robot0/{MANIFEST}"])["inputs"] == {"tool": "t"}
    assert list(report.written) == ["robot0/sub/deep/y.txt", "robot0/x.txt"]
    assert stat.S_IMODE((new / "robot0" / "x.txt").stat().st_mode) == 0o644
    assert stat.S_IMODE((new / "robot0" / "sub").stat().st_mode) == \
        stat.S_IMODE((old / "robot0" / "sub").stat().st_mode)
    assert sorted(p.name for p in new.iterdir()) == ["robot0"]  # no sibling left


def test_a_killed_run_s_sibling_is_removed_by_the_next_run(tmp_path: Path) -> None:
    stale = tmp_path / ".robot0.0a1b2c3d.tmp"
    (stale / "sub").mkdir(parents=True)
    (stale / "sub" / "half.txt").write_bytes(b"ha")
    other = tmp_path / ".robot9.0a1b2c3d.tmp"  # no folder of this run: left alone
    other.mkdir()
    link = tmp_path / ".robot0.deadbeef.tmp"  # not a directory of the tool's
    link.symlink_to(other)
    report = output.write(tmp_path, [robot()])
    assert report.cleaned == [".robot0.0a1b2c3d.tmp"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        ".robot0.deadbeef.tmp", ".robot9.0a1b2c3d.tmp", "robot0"]
    assert (tmp_path / "robot0" / "x.txt").read_bytes() == b"a\n"


def test_a_failure_while_writing_a_new_folder_leaves_nothing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = os.write
    calls = [0]

    def failing(fd: int, data: bytes) -> int:
        calls[0] += 1
        if calls[0] == 2:
            raise OSError(28, "No space left on device")
        return real(fd, data)

    monkeypatch.setattr(os, "write", failing)
    with pytest.raises(output.OutputError, match="No space left"):
        output.write(tmp_path, [robot("robot0"), robot("robot1")])
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("umask", "acl", "chmods"), [
    (0o022, False, 0),  # created 0644: nothing to change
    (0o002, False, 0),
    (0o077, False, 3),  # the umask clears bits of 0644: each file (and the manifest) chmod-ed
    (0o022, True, 3),  # a default ACL stands in for the umask
])
def test_every_file_of_a_new_folder_is_0644(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                            umask: int, acl: bool, chmods: int) -> None:
    real_chmod, real_listxattr = os.fchmod, os.listxattr
    modes: list[int] = []

    def fchmod(fd: int, mode: int) -> None:
        modes.append(mode)
        real_chmod(fd, mode)

    def listxattr(path: str) -> list[str]:
        return [*real_listxattr(path), *(["system.posix_acl_default"] if acl else [])]

    monkeypatch.setattr(os, "fchmod", fchmod)
    monkeypatch.setattr(os, "listxattr", listxattr)
    old = os.umask(umask)
    try:
        output.write(tmp_path, [robot()])
    finally:
        os.umask(old)
    assert modes == [0o644] * chmods
    assert [stat.S_IMODE(p.stat().st_mode) for p in sorted((tmp_path / "robot0").rglob("*"))
            if p.is_file()] == [0o644] * 3
    assert stat.S_IMODE((tmp_path / "robot0" / "sub").stat().st_mode) == 0o777 & ~umask


@pytest.mark.parametrize("rel", [
    "a", "a/b.txt", ".hidden/x", "...", "a/.../b", "a..b/c", "a//b", "./a", "a/./b", "a/",
    "/a", "..", "a/../b", "a/..", "", ".", "a/.", "a\0b", "é/ü",
])
def test_a_new_folder_s_paths_are_what_safe_path_gives(rel: str) -> None:
    try:
        expected: str | None = output.safe_path("/out/robot0", rel)
    except output.OutputError:
        expected = None
    try:
        found: str | None = output._below("/out/robot0", rel)
    except output.OutputError:
        found = None
    assert found == expected
