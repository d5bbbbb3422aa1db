"""`check` and `generate` skip describing a robot whose manifest records exactly its current
inputs and outputs (render/fresh.py), and describe it again — reporting as they always did —
when anything it was made of changed: the description, an included xacro file, a mesh that
sets the radius, a template, the tool's version, a missing or edited output.

The CLI runs in-process in a scratch copy of robots/ (the working directory), but for the
import test, which is about a fresh process.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from exports import hub, stl_ascii
from generation_support import ROBOT_NAMES, ROBOTS, run

import generator
from generator.base import hash_memo
from generator.base.resources import resource
from generator.cli import commands
from generator.pipeline import Described, describe_and_render
from generator.render import environment, fresh, output
from generator.render.output import MANIFEST, OutputSet

SKIDSTEER_WHEEL = ('<origin xyz="0 0 0" rpy="${pi/2} 0 0"/>\n        <geometry><cylinder '
                   'radius="${wheel_radius}" length="${wheel_width}"/></geometry>')
MESH_WHEEL = '<origin xyz="0 -0.02 0" rpy="0 0 0"/><geometry><mesh filename="wheel.stl"/>' \
    '</geometry>'



def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert text.count(old) >= 1, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new), encoding="utf-8")


@pytest.fixture
def described(monkeypatch: pytest.MonkeyPatch) -> list[Path]:
    """The robots the CLI describes (describe_and_render still runs for real)."""
    calls: list[Path] = []
    def counting(path: Path) -> tuple[Described, OutputSet | None]:
        calls.append(path)
        return describe_and_render(path)

    monkeypatch.setattr(commands, "describe_and_render", counting)
    return calls


@pytest.fixture
def repo(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
         capsys: pytest.CaptureFixture[str]) -> Path:
    """A scratch copy of robots/ (skidsteer's wheels are meshes, so a mesh sets its radius),
    generated once into generated/; the working directory."""
    root = tmp_path / "repo"
    shutil.copytree(ROBOTS, root / "robots")
    urdf = root / "robots" / "skidsteer" / "urdf"
    edit(urdf / "skidsteer.urdf.xacro", SKIDSTEER_WHEEL, MESH_WHEEL)
    (urdf / "wheel.stl").write_text(stl_ascii(hub(0.05, 0.04)), encoding="ascii")
    monkeypatch.chdir(root)
    code, _, err = run(capsys, "generate")
    assert (code, err) == (0, "")
    return root


def _files(root: Path) -> int:
    """What `check` counts: the generated files, manifests left out."""
    return sum(1 for p in (root / "generated").rglob("*") if p.is_file() and p.name != MANIFEST)


def test_the_manifest_records_every_input(repo: Path) -> None:
    quad = json.loads((repo / "generated" / "omniquad" / MANIFEST).read_text(encoding="utf-8"))
    assert sorted(quad["inputs"]["files"]) == [
        "robot.yaml", "urdf/mulinex_description/urdf/leg.xacro", "urdf/omniquad.urdf.xacro"]
    assert quad["inputs"]["packages"] == {"mulinex_description": "urdf/mulinex_description"}
    assert quad["inputs"]["tool"] == fresh.tool_fingerprint()
    skid = json.loads((repo / "generated" / "skidsteer" / MANIFEST).read_text(encoding="utf-8"))
    assert "urdf/wheel.stl" in skid["inputs"]["files"]


def test_an_unchanged_fleet_is_up_to_date_without_describing(
        repo: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(path: Path) -> None:
        raise AssertionError(f"described {path}")

    monkeypatch.setattr(commands, "describe_and_render", refuse)
    assert run(capsys, "check") == (0, f"generated: up to date ({_files(repo)} files)\n", "")
    code, out, err = run(capsys, "generate")
    assert (code, err) == (0, "")
    assert out.splitlines()[-1] == f"generated: 0 written, {_files(repo)} unchanged, 0 removed"


def _out_of_date(capsys: pytest.CaptureFixture[str], described: list[Path]) -> str:
    code, out, err = run(capsys, "check")
    assert code == 1 and "out of date in generated" in err, (out, err)
    assert described, "check did not describe the changed robot"
    return out


def test_an_edited_included_xacro_is_out_of_date(
        repo: Path, capsys: pytest.CaptureFixture[str], described: list[Path]) -> None:
    leg = repo / "robots" / "omniquad" / "urdf" / "mulinex_description" / "urdf" / "leg.xacro"
    edit(leg, 'name="upper_leg_length" value="0.2"', 'name="upper_leg_length" value="0.21"')
    out = _out_of_date(capsys, described)
    assert [p.parent.name for p in described] == ["omniquad"]
    assert "omniquad/" in out and "omnicar/" not in out


def test_an_edited_mesh_that_sets_the_radius_is_out_of_date(
        repo: Path, capsys: pytest.CaptureFixture[str], described: list[Path]) -> None:
    (repo / "robots" / "skidsteer" / "urdf" / "wheel.stl").write_text(
        stl_ascii(hub(0.06, 0.04)), encoding="ascii")
    out = _out_of_date(capsys, described)
    assert [p.parent.name for p in described] == ["skidsteer"]
    assert "0.06" in out


def test_an_edited_description_is_out_of_date(
        repo: Path, capsys: pytest.CaptureFixture[str], described: list[Path]) -> None:
    edit(repo / "robots" / "omnicar" / "robot.yaml", "z: 1.5}", "z: 1.25}")
    _out_of_date(capsys, described)
    assert [p.parent.name for p in described] == ["omnicar"]


@pytest.fixture
def templates(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """A copy of the templates the tool renders (and fingerprints) instead of its own."""
    copy = tmp_path / "templates"
    shutil.copytree(environment.TEMPLATES, copy)
    monkeypatch.setattr(environment, "TEMPLATES", copy)
    monkeypatch.setattr(fresh, "resource", lambda name: copy if name == "templates" else
                        resource(name))
    environment.environment.cache_clear()
    fresh.tool_fingerprint.cache_clear()
    yield copy
    environment.environment.cache_clear()
    fresh.tool_fingerprint.cache_clear()


def test_an_edited_template_is_out_of_date(
        repo: Path, templates: Path, capsys: pytest.CaptureFixture[str],
        described: list[Path]) -> None:
    readme = templates / "controller" / "__pkg__" / "README.md.j2"
    readme.write_text(readme.read_text(encoding="utf-8") + "One more line.\n", encoding="utf-8")
    out = _out_of_date(capsys, described)
    assert len(described) == len(ROBOT_NAMES)
    assert "+One more line." in out


def test_another_tool_version_describes_and_reports_as_before(
        repo: Path, capsys: pytest.CaptureFixture[str], described: list[Path],
        monkeypatch: pytest.MonkeyPatch) -> None:
    for module in (fresh, output):
        monkeypatch.setattr(module, "__version__", "9.9.9")
    fresh.tool_fingerprint.cache_clear()
    try:
        out = _out_of_date(capsys, described)
    finally:
        fresh.tool_fingerprint.cache_clear()
    assert len(described) == len(ROBOT_NAMES)
    # every folder's manifest (the robots' and the message package's), nothing else
    assert out.count(f"{MANIFEST} (on disk)") == len(ROBOT_NAMES) + 1
    assert f'"version": "{generator.__version__}"' in out


def test_a_missing_or_edited_output_describes_and_reports_it(
        repo: Path, capsys: pytest.CaptureFixture[str], described: list[Path]) -> None:
    package = repo / "generated" / "omnicar" / "omnicar_controller"
    (package / "package.xml").unlink()
    readme = package / "README.md"
    readme.write_text(readme.read_text(encoding="utf-8") + "edited\n", encoding="utf-8")
    out = _out_of_date(capsys, described)
    assert [p.parent.name for p in described] == ["omnicar"]
    assert "missing: omnicar/omnicar_controller/package.xml" in out
    assert "omnicar/omnicar_controller/README.md (on disk)" in out


def test_a_check_of_unchanged_robots_imports_none_of_the_heavy_modules(repo: Path) -> None:
    code = ("import sys\nfrom generator.cli import main\ncode = main.main(['check'])\n"
            "heavy = sorted(m for m in ('casadi', 'pinocchio', 'jinja2', 'trimesh', 'numpy', "
            "'jsonschema', 'xacro', 'matplotlib') "
            "if m in sys.modules)\nprint(code, heavy)\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=repo, capture_output=True,
                          text=True, check=True)
    assert done.stdout.splitlines()[-1] == "0 []", done.stdout + done.stderr


@pytest.mark.parametrize("line", ['name: "omnicar"', "name: omnicar  # its folder"])
def test_a_name_the_quick_scan_cannot_take_is_read_as_yaml_and_still_up_to_date(
        repo: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch,
        line: str) -> None:
    """fresh._robot_name takes a lone plain `name:` line as it is (a comment after it too) and
    parses anything else (here a quoted name) as YAML: the same folder either way."""
    edit(repo / "robots" / "omnicar" / "robot.yaml", "name: omnicar", line)
    assert run(capsys, "generate")[0] == 0

    def refuse(path: Path) -> None:
        raise AssertionError(f"described {path}")

    monkeypatch.setattr(commands, "describe_and_render", refuse)
    assert run(capsys, "check") == (0, f"generated: up to date ({_files(repo)} files)\n", "")


def test_an_output_replaced_by_a_link_to_the_same_bytes_describes_again(
        repo: Path, capsys: pytest.CaptureFixture[str], described: list[Path]) -> None:
    """A listed output must be the regular file itself: a symbolic link with the listed
    bytes is not taken from disk (the robot is described, and check reports as always)."""
    package = repo / "generated" / "kiwi" / "kiwi_controller"
    moved = repo / "package.xml.elsewhere"
    (package / "package.xml").rename(moved)
    (package / "package.xml").symlink_to(moved)
    run(capsys, "check")
    assert [p.parent.name for p in described] == ["kiwi"]


def test_a_check_of_unchanged_robots_makes_no_spool(
        repo: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    """The spool (a private temporary folder for rendered files) is made only when a robot is
    rendered."""
    def refuse(*args: object, **kwargs: object) -> str:
        raise AssertionError("made a spool")

    monkeypatch.setattr(output.tempfile, "mkdtemp", refuse)
    assert run(capsys, "check") == (0, f"generated: up to date ({_files(repo)} files)\n", "")


def test_an_output_edited_after_its_hash_was_recorded_is_out_of_date(
        repo: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], described: list[Path],
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A check records the hashes of settled files by their stat (base/hash_memo.py); the
    next check takes them from there. An edit keeping the size and the mtime still shows."""
    monkeypatch.setenv("MULINEX_GEN_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(hash_memo, "RACY_NS", 20_000_000)
    time.sleep(0.05)  # 2.5 x RACY_NS: every output has settled, the first check records it
    assert run(capsys, "check")[0] == 0 and described == []
    # one record per folder: the robots' and the message package's
    assert len(list((tmp_path / "cache" / "hashes").iterdir())) == len(ROBOT_NAMES) + 1
    readme = repo / "generated" / "omnicar" / "omnicar_controller" / "README.md"
    before = readme.stat()
    text = readme.read_text(encoding="utf-8")
    readme.write_text(text.replace("omnicar", "omnicaR", 1), encoding="utf-8")
    os.utime(readme, ns=(before.st_atime_ns, before.st_mtime_ns))
    out = _out_of_date(capsys, described)
    assert [p.parent.name for p in described] == ["omnicar"]
    assert "omnicar/omnicar_controller/README.md (on disk)" in out
