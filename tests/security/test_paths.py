"""Paths: nothing a description or a tampered output tree says can make mulinex-gen write,
delete or overwrite anything outside --out/<folder>, or a file it did not generate.

What the manifest may and may not do (output.read_manifest): it is the tool's own data but
lives in the user's tree, so it is treated as untrusted. An entry is only acted upon below
the folder it describes (no `..`, no absolute path, no symbolic link on the way, never the
link itself), and a file is only removed while its bytes still have the listed sha256. A file
inside the folder whose hash matches an entry cannot be told apart from a generated one: a
manifest edited to list such a file hands it to mulinex-gen, which removes it once no robot
produces it. That is documented behaviour (test_manifest_entry_with_matching_hash_...).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pytest
from secutil import copy_robot, run_cli, snapshot, snapshot_diff, stderr_problems

from generator.render.output import MANIFEST

ROBOT = "omnicar"
MSGS = "pi3hat_moteus_int_msgs"


@pytest.fixture
def world(tmp_path: Path) -> dict[str, Path]:
    """robots/omnicar, an empty --out, and an `outside` directory with a file in it."""
    robot = copy_robot(ROBOT, tmp_path / "robots")
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "victim.txt").write_text("precious\n")
    return {"root": tmp_path, "robot": robot, "yaml": robot / "robot.yaml",
            "out": tmp_path / "out", "outside": outside}


def generate(w: dict[str, Path], *extra: str) -> tuple[int, str, str]:
    r = run_cli(["generate", "--out", str(w["out"]), str(w["yaml"]), *extra])
    assert r.crash is None, r.crash
    return r.code, r.stdout, r.stderr


def generated(w: dict[str, Path]) -> dict[str, Path]:
    code, _, err = generate(w)
    assert code == 0, err
    return w


def sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


BAD_NAMES = ["../evil", "..", ".", "/abs", "/tmp/evil", "a/b", "omnicar/../..", "omnicar\n",
             "omnicar\n../x", "C:\\x", "~root", "$(pwd)", "omni car", "", "omnicar\x00",
             "\u202eomnicar", "omnicar_", "x" * 300]


@pytest.mark.parametrize("key", ["name", "ros.messages.package"])
@pytest.mark.parametrize("bad", BAD_NAMES, ids=[repr(n)[:30] for n in BAD_NAMES])
def test_names_that_would_escape_are_rejected(world: dict[str, Path], key: str,
                                              bad: str) -> None:
    text = world["yaml"].read_text(encoding="utf-8")
    value = json.dumps(bad)  # a JSON string is a YAML double-quoted scalar
    if key == "name":
        text = text.replace(f"name: {ROBOT}\n", f"name: {value}\n")
    else:  # omnicar has a ros: section without messages
        text = text.replace("ros:\n", f"ros:\n  messages: {{package: {value}}}\n", 1)
    world["yaml"].write_text(text, encoding="utf-8")
    before = snapshot(world["root"])
    code, out, err = generate(world)
    assert code == 1, (out, err)
    assert key in err
    assert not stderr_problems(err, world["yaml"].resolve(), text.encode())
    assert snapshot_diff(before, snapshot(world["root"])) == []


@pytest.mark.parametrize("link", [ROBOT, MSGS, f"{ROBOT}/{ROBOT}_controller",
                                  f"{ROBOT}/{ROBOT}_controller/include", f"{ROBOT}/docs"])
def test_a_folder_linking_outside_is_refused_and_nothing_is_written(
        world: dict[str, Path], link: str) -> None:
    out = world["out"]
    (out / link).parent.mkdir(parents=True, exist_ok=True)
    (out / link).symlink_to(world["outside"], target_is_directory=True)
    before = snapshot(world["root"])
    code, _, err = generate(world)
    assert code == 2, err
    assert err.startswith("mulinex-gen: error: ") and err.count("\n") == 1, err
    assert snapshot_diff(before, snapshot(world["root"])) == []


@pytest.mark.parametrize("rel", [f"{ROBOT}/{ROBOT}_controller/package.xml",
                                 f"{ROBOT}/{MANIFEST}", f"{MSGS}/package.xml"])
def test_a_generated_path_that_is_a_link_is_refused(world: dict[str, Path], rel: str) -> None:
    """Even a link whose target would be replaced, not written through: the tool never
    creates links, so a link there is the user's."""
    path = world["out"] / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    path.symlink_to(world["outside"] / "victim.txt")
    before = snapshot(world["root"])
    code, _, err = generate(world)
    assert code == 2, err
    assert "symbolic link" in err
    assert snapshot_diff(before, snapshot(world["root"])) == []


def test_out_itself_may_be_a_link(world: dict[str, Path]) -> None:
    """--out is the user's choice: a link to a directory is followed (documented)."""
    target = world["root"] / "real-out"
    target.mkdir()
    world["out"].symlink_to(target, target_is_directory=True)
    code, _, err = generate(world)
    assert code == 0, err
    assert (target / ROBOT / MANIFEST).is_file()
    assert world["out"].is_symlink()


def test_out_that_is_a_file_is_a_usage_error(world: dict[str, Path]) -> None:
    world["out"].write_text("not a directory\n")
    before = snapshot(world["root"])
    code, _, err = generate(world)
    assert code == 2
    assert err == f"mulinex-gen: error: {world['out']} is not a directory\n"
    assert snapshot_diff(before, snapshot(world["root"])) == []


def test_a_file_in_the_way_that_was_never_generated_is_not_overwritten(
        world: dict[str, Path]) -> None:
    mine = world["out"] / ROBOT / f"{ROBOT}_controller" / "README.md"
    mine.parent.mkdir(parents=True)
    mine.write_text("my own notes\n")
    before = snapshot(world["root"])
    code, _, err = generate(world)
    assert code == 2
    assert "exists but mulinex-gen did not generate it" in err
    assert snapshot_diff(before, snapshot(world["root"])) == []  # nothing at all written


def test_a_file_in_the_way_with_the_generated_bytes_is_adopted(world: dict[str, Path]) -> None:
    generated(world)
    manifest = world["out"] / ROBOT / MANIFEST
    manifest.unlink()  # e.g. lost; every file still holds exactly what would be generated
    code, _, err = generate(world)
    assert (code, err) == (0, "")
    assert manifest.is_file()


def _tamper(w: dict[str, Path], entries: dict[str, str]) -> None:
    manifest = w["out"] / ROBOT / MANIFEST
    data = json.loads(manifest.read_text())
    data["files"].update(entries)
    manifest.write_text(json.dumps(data))


def test_manifest_entries_outside_the_folder_are_never_acted_upon(
        world: dict[str, Path]) -> None:
    generated(world)
    folder = world["out"] / ROBOT
    victim = world["outside"] / "victim.txt"
    (folder / "linkdir").symlink_to(world["outside"], target_is_directory=True)
    (folder / "linkfile").symlink_to(victim)
    (world["out"] / "sibling.txt").write_text("next to the folder\n")
    digest = sha(victim)
    _tamper(world, {
        "../../outside/victim.txt": digest,
        str(victim): digest,
        f"{ROBOT}_controller/../../../outside/victim.txt": digest,
        "linkdir/victim.txt": digest,
        "linkfile": digest,
        "../sibling.txt": sha(world["out"] / "sibling.txt"),
        "": digest, ".": digest, "a\x00b": digest, "..": digest,
    })
    before = snapshot(world["root"])
    r = run_cli(["check", "--out", str(world["out"]), str(world["yaml"])])
    assert r.crash is None, r.crash
    obsolete = [line for line in r.stdout.splitlines() if line.startswith("obsolete:")]
    assert obsolete == []  # none of the entries is looked at, the manifest diff shows them
    code, _, err = generate(world)
    assert (code, err) == (0, ""), err
    changes = snapshot_diff(before, snapshot(world["root"]))
    # only the manifest is rewritten (now without the bogus entries)
    assert set(changes) == {f"changed out/{ROBOT}/{MANIFEST}", f"touched out/{ROBOT} (mtime)"}
    assert victim.read_text() == "precious\n"
    assert (folder / "linkdir").is_symlink() and (folder / "linkfile").is_symlink()
    assert set(json.loads((folder / MANIFEST).read_text())["files"]) == {
        p.relative_to(folder).as_posix() for p in folder.rglob("*")
        if p.is_file() and not p.is_symlink() and p.name != MANIFEST}


def test_manifest_entry_with_matching_hash_hands_the_file_over(world: dict[str, Path]) -> None:
    """Documented: a file inside the folder that the manifest lists with its true sha256 is
    indistinguishable from a generated one, and is removed as obsolete. With any other
    hash it is kept and reported; a file not listed is never touched."""
    generated(world)
    folder = world["out"] / ROBOT
    listed = folder / "docs" / "listed.txt"
    edited = folder / "docs" / "edited.txt"
    unlisted = folder / "docs" / "unlisted.txt"
    for f in (listed, edited, unlisted):
        f.write_text(f"{f.name}\n")
    _tamper(world, {"docs/listed.txt": sha(listed), "docs/edited.txt": "0" * 64})
    code, _, err = generate(world)
    assert code == 0
    assert not listed.exists()
    assert edited.read_text() == "edited.txt\n" and unlisted.read_text() == "unlisted.txt\n"
    assert err == f"kept: {world['out']}/{ROBOT}/docs/edited.txt (no longer generated, but " \
                  "modified by hand)\n"


@pytest.mark.parametrize("content", [b"", b"{", b"[]", b"null", b'{"files": []}',
                                     b'{"files": {"a": 1, "b": null}}', b"[" * 100_000,
                                     b"\xff\xfe", b'{"files": {"docs": "x"}}'])
def test_a_broken_manifest_is_ignored(world: dict[str, Path], content: bytes) -> None:
    generated(world)
    manifest = world["out"] / ROBOT / MANIFEST
    manifest.write_bytes(content)
    code, _, err = generate(world)
    assert (code, err) == (0, "")
    assert json.loads(manifest.read_text())["generator"] == "mulinex-gen"


def test_manifest_that_is_a_directory_is_refused(world: dict[str, Path]) -> None:
    (world["out"] / ROBOT / MANIFEST).mkdir(parents=True)
    code, _, err = generate(world)
    assert code == 2 and "in the way" in err, err


def test_generated_files_stay_below_their_folder(world: dict[str, Path]) -> None:
    generated(world)
    out = world["out"].resolve()
    for path in world["out"].rglob("*"):
        assert path.resolve().is_relative_to(out)
        assert not path.is_symlink()
    assert sorted(os.listdir(world["out"])) == [ROBOT, MSGS]


def test_two_robots_with_one_name_are_refused(world: dict[str, Path]) -> None:
    """Both would write (and prune) the same folder; the output refuses before writing."""
    twin = copy_robot(ROBOT, world["root"] / "elsewhere")
    before = snapshot(world["root"])
    code, _, err = generate(world, str(twin / "robot.yaml"))
    assert code == 2
    assert err == (f"mulinex-gen: error: several descriptions generate {ROBOT} below "
                   f"{world['out']} (robots with the same name); give each robot its own name\n")
    assert snapshot_diff(before, snapshot(world["root"])) == []


def test_a_message_package_named_like_the_robot_is_invalid(world: dict[str, Path]) -> None:
    text = world["yaml"].read_text(encoding="utf-8")
    world["yaml"].write_text(text.replace("ros:\n", f"ros:\n  messages: {{package: {ROBOT}}}\n",
                                          1), encoding="utf-8")
    code, _, err = generate(world)
    assert code == 1
    assert "ros.messages.package: the message package must not be named like the robot" in err
    assert not world["out"].exists()
