"""`generate` and `check` on a scratch copy of robots/: what is written, rewritten, kept,
removed and refused, and that the output does not depend on the process.

The CLI runs in-process (generator.cli.main, working directory = the scratch repository),
except for the determinism test, which is about separate processes.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from generation_support import (
    GENERATED,
    MESSAGE_PACKAGES,
    ROBOT_NAMES,
    ROBOTS,
    read_tree,
    run,
    snapshot,
)

import generator
from generator.cli import commands
from generator.cli import main as cli
from generator.pipeline import Described, describe, describe_and_render, resolve_description
from generator.render.assemble import outputs
from generator.render.output import MANIFEST, OutputSet

ROBOT = "omnicar"
MSGS = MESSAGE_PACKAGES[0]
CONFIG = f"{ROBOT}/{ROBOT}_controller/config/{ROBOT}_controllers.yaml"
CORE = f"{ROBOT}/{ROBOT}_controller/include/{ROBOT}_controller/core/params.hpp"
SVG = f"{ROBOT}/docs/wheel_layout.svg"
# What the robot no longer produces once remove_wheels() took its wheels away.
WITHOUT_WHEELS = (SVG, f"{ROBOT}/docs/wheel_saturation.svg",
                  *(f"{ROBOT}/{ROBOT}_controller/include/{ROBOT}_controller/core/{h}.hpp"
                    for h in ("kinematics", "twist_filter", "wheel_commands", "odometry",
                              "wheel_saturation", "chaining")),
                  *(f"{ROBOT}/{ROBOT}_controller/test/test_{t}.cpp"
                    for t in ("kinematics", "twist", "wheel_modes", "odometry",
                              "wheel_saturation", "chaining")))


def _golden_files(folder: str) -> list[str]:
    manifest = json.loads((GENERATED / folder / MANIFEST).read_text(encoding="utf-8"))
    return [f"{folder}/{rel}" for rel in [*sorted(manifest["files"]), MANIFEST]]


# Every file `generate robots/omnicar` produces (its folder and its message package),
# as committed (the parametrisation needs them before anything is rendered).
OMNICAR_FILES = _golden_files(ROBOT) + _golden_files(MSGS)


# The CLI's wording, in one place.
def up_to_date(out_dir: str, files: int) -> str:
    return f"{out_dir}: up to date ({files} files)\n"


def kept(path: str) -> str:
    return f"kept: {path} (no longer generated, but modified by hand)\n"


def out_of_date(count: int, command: str) -> str:
    return f"mulinex-gen: {count} generated file(s) out of date in generated; run `{command}`\n"


ROW = re.compile(r"^(\S+)\s+(\d+) files\s+(\d+) written\s+(\d+) unchanged\s+(\d+) removed$")
SUMMARY = re.compile(r"^(\S+): (\d+) written, (\d+) unchanged, (\d+) removed$")


def generate_report(out: str) -> tuple[dict[str, tuple[int, ...]], tuple[object, ...]]:
    """The per-folder table and the summary line of `generate` (which must add up)."""
    lines = out.splitlines()
    assert lines, "generate printed nothing"
    summary = SUMMARY.match(lines[-1])
    assert summary, lines[-1]
    rows = {}
    for line in lines[:-1]:
        row = ROW.match(line)
        assert row, f"unexpected generate output line {line!r}"
        rows[row[1]] = tuple(int(x) for x in row.groups()[1:])
    totals = tuple(int(x) for x in summary.groups()[1:])
    assert tuple(sum(r[i] for r in rows.values()) for i in (1, 2, 3)) == totals, out
    for folder, (files, written, unchanged, _) in rows.items():
        assert written + unchanged == files, folder
    return rows, (summary[1], *totals)



def tree_of(sets: list[OutputSet]) -> dict[str, bytes]:
    return {f"{s.folder}/{rel}": content for s in sets
            for rel, content in s.with_manifest().items()}


def render(robot_dirs: list[Path]) -> dict[str, bytes]:
    """What the current descriptions in robot_dirs render to (path below --out -> bytes)."""
    results = [describe(d) for d in robot_dirs]
    assert all(r.ok for r in results), [d.format() for r in results for d in r.diagnostics]
    return tree_of(outputs([(r.robot, r.kinematics) for r in results
                            if r.robot is not None and r.kinematics is not None]))


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{old!r} not exactly once in {path}"
    path.write_text(text.replace(old, new), encoding="utf-8")


def remove_wheels(robot_yaml: Path) -> None:
    """Switch a robot to `drive: none` (no wheel keys, no motor table for the wheels): it
    loses docs/wheel_layout.svg."""
    text, count = re.subn(r"^wheels:\n(?:  .*\n)+", "wheels:\n  drive: none\n",
                          robot_yaml.read_text(encoding="utf-8"), flags=re.MULTILINE)
    assert count == 1
    text, count = re.subn(r"^  motors:\n(?:    .*\n)+", "", text, flags=re.MULTILINE)
    assert count == 1
    robot_yaml.write_text(text, encoding="utf-8")


def one_byte_edit(content: bytes) -> tuple[bytes, str, str]:
    """content with one ASCII letter of its second half upper-cased; (new, old line, new line)."""
    i = next(i for i in range(len(content) // 2, len(content)) if 97 <= content[i] <= 122)
    edited = content[:i] + bytes([content[i] - 32]) + content[i + 1:]
    line = content[:i].count(b"\n")
    return (edited, content.decode().splitlines()[line], edited.decode().splitlines()[line])


def diff_headers(out: str) -> list[str]:
    """The files named by the unified diffs of `check` (--- X (on disk))."""
    return re.findall(r"^--- (.+) \(on disk\)$", out, flags=re.MULTILINE)


_RENDERED: dict[tuple[tuple[str, ...], bytes], tuple[Described, OutputSet | None]] = {}


def _memo_describe_and_render(path: Path) -> tuple[Described, OutputSet | None]:
    source = resolve_description(path).resolve()
    key = (source.parts[-3:], source.read_bytes())  # what the rendering depends on here
    if key not in _RENDERED:
        _RENDERED[key] = describe_and_render(path)
    return _RENDERED[key]


@pytest.fixture
def memo_render(monkeypatch: pytest.MonkeyPatch) -> None:
    """Render each unchanged description once per session (the CLI, output.write and
    output.check still run for real). Only for tests that never change robots/ or URDFs."""
    monkeypatch.setattr(commands, "describe_and_render", _memo_describe_and_render)


@pytest.fixture(scope="module")
def files(rendered: dict[str, OutputSet]) -> int:
    """How many files `generate robots/omnicar` produces (manifests not counted)."""
    return len(rendered[ROBOT].files) + len(rendered[MSGS].files)


@pytest.fixture
def repo(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A scratch repository holding a copy of robots/ (the working directory)."""
    root = tmp_path / "repo"
    shutil.copytree(ROBOTS, root / "robots")
    monkeypatch.chdir(root)
    return root


@pytest.fixture(scope="module")
def generated_template(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A scratch repository with robots/ copied and `generate` run once into generated/."""
    root = tmp_path_factory.mktemp("template") / "repo"
    shutil.copytree(ROBOTS, root / "robots")
    assert cli.main(["generate", *(str(root / "robots" / r) for r in ROBOT_NAMES),
                     "--out", str(root / "generated")]) == 0
    yield root


@pytest.fixture
def generated_repo(generated_template: Path, tmp_path: Path,
                   monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> Path:
    """A copy of the generated template (mtimes preserved), as the working directory."""
    capsys.readouterr()
    root = tmp_path / "repo"
    shutil.copytree(generated_template, root, symlinks=True)
    monkeypatch.chdir(root)
    return root


def test_generate_writes_everything_then_nothing(
        repo: Path, capsys: pytest.CaptureFixture[str], rendered: dict[str, OutputSet]) -> None:
    expected = tree_of(list(rendered.values()))
    count = sum(len(s.files) for s in rendered.values())  # manifests are not counted
    (repo / "out").mkdir()
    code, out, err = run(capsys, "generate", "--out", "out")
    assert (code, err) == (0, "")
    rows, summary = generate_report(out)
    assert summary == ("out", count, 0, 0)
    assert rows == {f"out/{s.folder}": (len(s.files), len(s.files), 0, 0)
                    for s in rendered.values()}
    assert read_tree(repo / "out") == expected

    before = snapshot(repo / "out")
    code, out, err = run(capsys, "generate", "--out", "out")
    assert (code, err) == (0, "")
    assert generate_report(out)[1] == ("out", 0, count, 0)
    assert snapshot(repo / "out") == before  # bytes, mtime_ns and inode of every file and dir
    assert run(capsys, "check", "--out", "out") == (0, up_to_date("out", count), "")


def test_default_out_is_generated(repo: Path, capsys: pytest.CaptureFixture[str],
                                  rendered: dict[str, OutputSet], files: int) -> None:
    code, out, err = run(capsys, "generate", f"robots/{ROBOT}")
    assert (code, err) == (0, "")
    assert generate_report(out)[1] == ("generated", files, 0, 0)
    assert read_tree(repo / "generated") == tree_of([rendered[ROBOT], rendered[MSGS]])


@pytest.mark.parametrize("rel", OMNICAR_FILES)
def test_one_byte_edit_is_reported_and_repaired(
        rel: str, generated_repo: Path, capsys: pytest.CaptureFixture[str],
        memo_render: None, files: int) -> None:
    target = generated_repo / "generated" / rel
    original = target.read_bytes()
    edited, old_line, new_line = one_byte_edit(original)
    target.write_bytes(edited)

    code, out, err = run(capsys, "check", f"robots/{ROBOT}")
    assert code == 1
    assert diff_headers(out) == [rel]
    assert out.startswith(f"--- {rel} (on disk)\n+++ {rel} (generated)\n@@ -")
    assert f"-{new_line}" in out.splitlines() and f"+{old_line}" in out.splitlines()
    assert err == out_of_date(1, f"mulinex-gen generate robots/{ROBOT}")

    written = 0 if rel.endswith(MANIFEST) else 1  # the manifest is bookkeeping, not counted
    code, out, err = run(capsys, "generate", f"robots/{ROBOT}")
    assert (code, err) == (0, "")
    assert generate_report(out)[1] == ("generated", written, files - written, 0)
    assert target.read_bytes() == original
    assert run(capsys, "check", f"robots/{ROBOT}") == (0, up_to_date("generated", files), "")


def test_description_change_is_reported_and_repaired(
        generated_repo: Path, capsys: pytest.CaptureFixture[str], files: int) -> None:
    edit(generated_repo / "robots" / ROBOT / "robot.yaml", "twist_limits: {x: 1.0,",
         "twist_limits: {x: 0.9,")
    code, out, err = run(capsys, "check", f"robots/{ROBOT}")
    assert code == 1
    changed = diff_headers(out)
    assert {CONFIG, CORE, f"{ROBOT}/{MANIFEST}"} <= set(changed)
    assert all(path.startswith(f"{ROBOT}/") for path in changed), changed
    lines = out.splitlines()
    assert "-    twist_max_x: 1.0  # [m/s]" in lines and "+    twist_max_x: 0.9  # [m/s]" in lines
    assert "-  double twist_limit_x = 1.0;    // [m/s]" in lines
    assert "+  double twist_limit_x = 0.9;    // [m/s]" in lines
    assert err == out_of_date(len(changed), f"mulinex-gen generate robots/{ROBOT}")

    code, out, err = run(capsys, "generate", f"robots/{ROBOT}")
    assert (code, err) == (0, "")
    rows, summary = generate_report(out)
    assert summary == ("generated", len(changed) - 1, files - len(changed) + 1, 0)
    assert rows[f"generated/{ROBOT}"][1] == len(changed) - 1
    assert run(capsys, "check", f"robots/{ROBOT}") == (0, up_to_date("generated", files), "")
    expected = render([generated_repo / "robots" / ROBOT])
    assert {k: v for k, v in read_tree(generated_repo / "generated").items()
            if k.startswith((f"{ROBOT}/", f"{MSGS}/"))} == expected


def test_hand_written_files_survive_and_are_ignored(
        generated_repo: Path, capsys: pytest.CaptureFixture[str], files: int) -> None:
    out_dir = generated_repo / "generated"
    mine = [out_dir / ROBOT / f"{ROBOT}_controller" / "NOTES.md",
            out_dir / ROBOT / "extra" / "x.txt",
            out_dir / ROBOT / "docs" / "mine.txt"]  # next to a file that becomes obsolete
    for path in mine:
        path.parent.mkdir(exist_ok=True)
        path.write_text(f"hand-written {path.name}\n", encoding="utf-8")
    before = {p: snapshot(p.parent)[p.name] for p in mine}
    assert run(capsys, "check", f"robots/{ROBOT}") == (0, up_to_date("generated", files), "")

    one_byte = out_dir / CORE
    one_byte.write_bytes(one_byte_edit(one_byte.read_bytes())[0])
    remove_wheels(generated_repo / "robots" / ROBOT / "robot.yaml")
    code, out, err = run(capsys, "generate", f"robots/{ROBOT}")
    assert (code, err) == (0, "")
    obsolete = len(WITHOUT_WHEELS)
    assert generate_report(out)[1][3] == obsolete
    assert {p: snapshot(p.parent)[p.name] for p in mine} == before
    assert sorted(os.listdir(out_dir / ROBOT / "docs")) == ["mine.txt"]
    assert run(capsys, "check", f"robots/{ROBOT}") == (
        0, up_to_date("generated", files - obsolete), "")


def test_obsolete_file_is_reported_and_removed(
        generated_repo: Path, capsys: pytest.CaptureFixture[str]) -> None:
    remove_wheels(generated_repo / "robots" / ROBOT / "robot.yaml")
    code, out, _ = run(capsys, "check", f"robots/{ROBOT}")
    assert code == 1
    for path in WITHOUT_WHEELS:
        assert f"obsolete: {path} (generated before, no longer produced)\n" in out

    code, out, err = run(capsys, "generate", f"robots/{ROBOT}")
    assert (code, err) == (0, "")
    assert generate_report(out)[0][f"generated/{ROBOT}"][3] == len(WITHOUT_WHEELS)
    assert not (generated_repo / "generated" / ROBOT / "docs").exists()  # emptied dir removed
    manifest = json.loads((generated_repo / "generated" / ROBOT / MANIFEST).read_text())
    assert "docs/wheel_layout.svg" not in manifest["files"]
    expected = render([generated_repo / "robots" / ROBOT])
    assert run(capsys, "check", f"robots/{ROBOT}") == (
        0, up_to_date("generated", len(expected) - 2), "")
    assert {k: v for k, v in read_tree(generated_repo / "generated").items()
            if k.startswith((f"{ROBOT}/", f"{MSGS}/"))} == expected


def test_obsolete_file_edited_by_hand_is_kept(
        generated_repo: Path, capsys: pytest.CaptureFixture[str], files: int) -> None:
    svg = generated_repo / "generated" / SVG
    svg.write_bytes(svg.read_bytes() + b"<!-- my annotation -->\n")
    edited = svg.read_bytes()
    remove_wheels(generated_repo / "robots" / ROBOT / "robot.yaml")
    code, out, err = run(capsys, "generate", f"robots/{ROBOT}")
    assert code == 0
    assert err == kept(f"generated/{SVG}")
    assert generate_report(out)[1][3] == len(WITHOUT_WHEELS) - 1  # all but the edited one
    assert svg.read_bytes() == edited
    # From now on it is a hand-written file: check ignores it.
    assert run(capsys, "check", f"robots/{ROBOT}") == (
        0, up_to_date("generated", files - len(WITHOUT_WHEELS)), "")


def test_kept_file_is_not_overwritten_when_generated_again(
        generated_repo: Path, capsys: pytest.CaptureFixture[str]) -> None:
    svg = generated_repo / "generated" / SVG
    svg.write_bytes(svg.read_bytes() + b"<!-- my annotation -->\n")
    edited = svg.read_bytes()
    description = generated_repo / "robots" / ROBOT / "robot.yaml"
    original = description.read_bytes()
    remove_wheels(description)
    assert run(capsys, "generate", f"robots/{ROBOT}")[2] == kept(f"generated/{SVG}")
    description.write_bytes(original)  # the robot has wheels again: the svg is produced again
    run(capsys, "generate", f"robots/{ROBOT}")
    assert svg.read_bytes() == edited


def test_invalid_description_writes_nothing(
        generated_repo: Path, capsys: pytest.CaptureFixture[str]) -> None:
    robots = generated_repo / "robots"
    edit(robots / "skidsteer" / "robot.yaml", "{x: 1.2,", "{x: 1.1,")  # valid, would rewrite
    edit(robots / ROBOT / "robot.yaml", "twist_limits: {x: 1.0,", "twist_limits: {x: -1.0,")
    before = snapshot(generated_repo)
    code, out, err = run(capsys, "generate")
    assert (code, out) == (1, "")
    assert err == ("robots/omnicar/robot.yaml:27:21: wheels.twist_limits.x: -1.0 is below the "
                   "minimum 0; use a value in range\n"
                   "mulinex-gen: nothing written (fix the errors above)\n")
    assert snapshot(generated_repo) == before

    assert run(capsys, "generate", "--out", "fresh")[0] == 1
    assert not (generated_repo / "fresh").exists()
    code, out, _ = run(capsys, "check")
    assert (code, out) == (1, "")
    assert snapshot(generated_repo) == before


@pytest.mark.parametrize("link", [ROBOT, f"{ROBOT}/{ROBOT}_controller"])
def test_output_folder_linking_outside_is_refused(
        repo: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], link: str,
        memo_render: None) -> None:
    outside = tmp_path / "outside"
    outside.mkdir()
    (repo / "generated" / link).parent.mkdir(parents=True)
    (repo / "generated" / link).symlink_to(outside, target_is_directory=True)
    reason = (f"generated/{ROBOT} leads outside generated; remove the link" if link == ROBOT
              else f"generated/{link} is a symbolic link; mulinex-gen does not write "
              "through links")
    for command in ("generate", "check"):
        assert run(capsys, command, f"robots/{ROBOT}") == (
            2, "", f"mulinex-gen: error: {reason}\n")
        assert list(outside.iterdir()) == []


def test_refused_output_writes_nothing_at_all(
        repo: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], memo_render: None) -> None:
    outside = tmp_path / "outside"
    outside.mkdir()
    (repo / "generated").mkdir()
    (repo / "generated" / ROBOT_NAMES[-1]).symlink_to(outside, target_is_directory=True)
    assert run(capsys, "generate")[0] == 2
    assert list(outside.iterdir()) == []
    assert sorted(os.listdir(repo / "generated")) == [ROBOT_NAMES[-1]]


def test_out_is_followed_as_given_and_nothing_escapes_it(
        repo: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], memo_render: None) -> None:
    # --out is the user's explicit choice: a path through a link is followed (a generated/
    # that is a link to a build volume is legitimate); what may not happen is a write outside
    # that directory, which the robot-folder and manifest rules prevent (tests above).
    outside = tmp_path / "outside"
    outside.mkdir()
    (repo / "link").symlink_to(outside, target_is_directory=True)
    code, _, err = run(capsys, "generate", f"robots/{ROBOT}", "--out", "link/generated")
    assert code == 0, err
    assert sorted(p.name for p in outside.iterdir()) == ["generated"]
    assert sorted(p.name for p in (outside / "generated").iterdir()) == sorted(
        [ROBOT, "pi3hat_moteus_int_msgs"])


def test_output_is_independent_of_hash_seed_and_working_directory(
        tmp_path: Path, rendered: dict[str, OutputSet]) -> None:
    seeds = ("0", "1", "12345")
    procs = []
    for seed in seeds:
        cwd = tmp_path / f"cwd-{seed}"
        cwd.mkdir()
        env = {**os.environ, "PYTHONHASHSEED": seed,  # and the generator this test imported
               "PYTHONPATH": os.pathsep.join([str(Path(generator.__file__).parents[1]),
                                              os.environ.get("PYTHONPATH", "")])}
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "generator", "generate", "--quiet",
             *(str(ROBOTS / r) for r in ROBOT_NAMES), "--out", str(tmp_path / f"out-{seed}")],
            cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
    for proc in procs:
        out, err = proc.communicate(timeout=300)
        assert (proc.returncode, out, err) == (0, "", "")
    trees = [read_tree(tmp_path / f"out-{seed}") for seed in seeds]
    assert trees[0] == trees[1] == trees[2]
    assert trees[0] == tree_of(list(rendered.values()))
