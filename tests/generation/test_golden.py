"""The committed generated/ tree is exactly what the example robots render to (golden files).

Every example robot is rendered in memory (pipeline.describe + assemble.outputs) and
compared file by file with generated/ through generator.render.output.check. On a difference the
unified diff is printed with the command that updates the golden files:

    python -m pytest tests/generation/test_golden.py --update-golden

which writes the rendered files through generator.render.output.write instead of failing
(`mulinex-gen generate` does the same).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from generation_support import GENERATED, MESSAGE_PACKAGES, ROBOT_NAMES, UPDATE_GOLDEN

from generator.render import output
from generator.render.output import MANIFEST, OutputSet

FOLDERS = (*ROBOT_NAMES, *MESSAGE_PACKAGES)


@pytest.fixture(scope="module")
def update_golden(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-golden"))


def golden_problems(out: Path, sets: list[OutputSet], update: bool) -> list[str]:
    """What differs between `sets` and the files below `out` (after writing them if `update`).

    Besides output.check (missing, changed and obsolete files), a folder must hold no file
    the renderer does not produce: a stray file in the golden tree is a stale artefact.
    """
    if update:
        report = output.write(out, sets)
        for path in report.written + report.removed:
            print(f"updated golden file: {out / path}")
        for path in report.kept:
            print(f"kept (obsolete, modified by hand; delete it): {out / path}")
    problems = [d.diff for d in output.check(out, sets)]
    for s in sets:
        expected = {*s.files, MANIFEST}
        folder = out / s.folder
        present = {p.relative_to(folder).as_posix() for p in folder.rglob("*")
                   if p.is_file() or p.is_symlink()} if folder.is_dir() else set()
        problems += [f"not generated (remove it from the golden tree): {s.folder}/{rel}\n"
                     for rel in sorted(present - expected)]
    return problems


def fail_with(problems: list[str], what: str) -> None:
    pytest.fail("".join(problems) + f"\n{len(problems)} difference(s) in {what}.\n"
                f"If the change is intended, update the golden files with:\n"
                f"    {UPDATE_GOLDEN}\n(or `mulinex-gen generate`) and commit them.",
                pytrace=False)


def test_every_example_robot_and_message_package_is_rendered(
        rendered: dict[str, OutputSet]) -> None:
    assert sorted(rendered) == sorted(FOLDERS)


@pytest.mark.parametrize("folder", FOLDERS)
def test_golden_files(folder: str, rendered: dict[str, OutputSet], update_golden: bool) -> None:
    problems = golden_problems(GENERATED, [rendered[folder]], update_golden)
    if problems:
        fail_with(problems, f"generated/{folder}")


def test_no_stale_output_folders() -> None:
    """A folder of generated/ whose robot (or message package) no longer exists is stale."""
    present = sorted(p.name for p in GENERATED.iterdir())
    assert present == sorted(FOLDERS), (
        f"generated/ holds {present}, the examples produce {sorted(FOLDERS)}; "
        "`git rm -r` the folders of robots that were removed")


def test_update_flag_writes_through_output_write(
        tmp_path: Path, rendered: dict[str, OutputSet]) -> None:
    """The --update-golden path on a scratch tree: fail -> update -> clean, strays reported."""
    sets = [rendered[ROBOT_NAMES[0]]]
    before = golden_problems(tmp_path, sets, update=False)
    expected_missing = sorted(f"missing: {sets[0].folder}/{rel}\n"
                              for rel in {*sets[0].files, MANIFEST})
    assert sorted(before) == expected_missing
    assert not tmp_path.joinpath(sets[0].folder).exists()  # checking writes nothing

    assert golden_problems(tmp_path, sets, update=True) == []
    written = {p.relative_to(tmp_path / sets[0].folder).as_posix(): p.read_bytes()
               for p in (tmp_path / sets[0].folder).rglob("*") if p.is_file()}
    assert written == sets[0].with_manifest()

    stray = tmp_path / sets[0].folder / "stray.txt"
    stray.write_text("left over\n")
    assert golden_problems(tmp_path, sets, update=True) == [
        f"not generated (remove it from the golden tree): {sets[0].folder}/stray.txt\n"]
    assert stray.read_text() == "left over\n"  # update never deletes what it did not write

    with pytest.raises(pytest.fail.Exception) as failed:
        fail_with(["--- a\n"], "x")
    assert UPDATE_GOLDEN in str(failed.value)
