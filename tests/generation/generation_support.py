"""Paths, the example robots and small tree helpers shared by the generation tests.

Imported by the test modules of this folder (pytest puts the folder on sys.path).
Everything here is computed from the repository's files at import time, so that tests
can be parametrised at collection without running the (slower) pipeline.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml

from generator.cli.main import main
from generator.pipeline import discover
from generator.source import schema

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = ROOT / "robots"
GENERATED = ROOT / "generated"
CLANG_FORMAT_STYLE = ROOT / ".clang-format"
UPDATE_GOLDEN = "python -m pytest tests/generation/test_golden.py --update-golden"

# Filled by test_core_cpp.py, printed by conftest.py at the end of the session:
# robot -> variant -> (tests run, build seconds, run seconds); and the wall clock of the builds.
CPP_REPORT: dict[str, dict[str, tuple[int, float, float]]] = {}
CPP_WALL: dict[str, float] = {}


def raw_description(path: Path) -> dict[str, Any]:
    """robot.yaml as plain data with the schema defaults filled in (independent of the model)."""
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert isinstance(data, dict), path
    filled: dict[str, Any] = schema.with_defaults(data)
    return filled


DESCRIPTIONS: dict[str, dict[str, Any]] = {
    p.parent.name: raw_description(p) for p in discover(ROBOTS)
}
ROBOT_NAMES: tuple[str, ...] = tuple(DESCRIPTIONS)
MESSAGE_PACKAGES: tuple[str, ...] = tuple(sorted(
    {d["ros"]["messages"]["package"] for d in DESCRIPTIONS.values()}))


def sim_interfaces(robot: str) -> bool:
    """The robot's controller claims the sim interface set (the gazebo profile's default)."""
    hardware = DESCRIPTIONS[robot]["hardware"]
    default = "sim" if hardware["profile"] == "gazebo" else "pi3hat"
    return bool(hardware.get("interfaces", default) == "sim")


def package_dir(robot: str, root: Path = GENERATED) -> Path:
    return root / robot / f"{robot}_controller"


def class_name(robot: str) -> str:
    """The class the README documents: `omni_quad` -> `OmniQuadController`."""
    return "".join(part.capitalize() for part in robot.split("_")) + "Controller"


def motors(robot: str) -> list[str]:
    """Wheel joints (in position order of robots.yaml) then the other joints."""
    d = DESCRIPTIONS[robot]
    wheels: list[str] = []
    if d["wheels"]["drive"] != "none":
        for joints in d["wheels"]["joints"].values():
            wheels += [joints] if isinstance(joints, str) else list(joints)
    return wheels + list(d["joints"])


def read_tree(root: Path) -> dict[str, bytes]:
    """Every regular file below root: relative POSIX path -> bytes."""
    return {p.relative_to(root).as_posix(): p.read_bytes()
            for p in sorted(root.rglob("*")) if p.is_file() and not p.is_symlink()}


@dataclass(frozen=True)
class Entry:
    kind: str  # file | dir | link
    content: bytes | str | None  # file bytes, link target
    mtime_ns: int
    inode: int
    mode: int


def snapshot(root: Path) -> dict[str, Entry]:
    """Everything below root (files, directories, links) with bytes, mtime_ns and inode."""
    found: dict[str, Entry] = {}
    if not root.exists():
        return found
    for dirpath, dirnames, filenames in os.walk(root):
        for name in [*dirnames, *filenames]:
            path = Path(dirpath) / name
            st = path.lstat()
            rel = path.relative_to(root).as_posix()
            if path.is_symlink():
                found[rel] = Entry("link", os.readlink(path), st.st_mtime_ns, st.st_ino,
                                   st.st_mode)
            elif path.is_dir():
                found[rel] = Entry("dir", None, st.st_mtime_ns, st.st_ino, st.st_mode)
            else:
                found[rel] = Entry("file", path.read_bytes(), st.st_mtime_ns, st.st_ino,
                                   st.st_mode)
    return found


def generate_package(robot_dir: Path, name: str, tmp_path: Path) -> Path:
    """Generate `robot_dir` (it must be valid) below tmp_path; returns its controller package."""
    out = tmp_path / "generated"
    assert main(["generate", "-q", "--out", str(out), str(robot_dir)]) == 0
    return out / name / f"{name}_controller"


def build_and_run_core_tests(package: Path, tmp_path: Path) -> str:
    """Build a generated package's core GoogleTests with the flags of tests/cpp/core_tests
    (-Werror) and run them; returns --gtest_list_tests."""
    cmake = shutil.which("cmake")
    if cmake is None:
        pytest.skip("cmake is not installed")
    build = tmp_path / "build"
    generator = ["-G", "Ninja"] if shutil.which("ninja") else []
    steps = [[cmake, "-S", str(ROOT / "tests" / "cpp" / "core_tests"), "-B", str(build),
              *generator, f"-DPACKAGE_DIR={package}", "-DSANITIZE=OFF"],
             [cmake, "--build", str(build), "--parallel", "2"]]
    for step in steps:
        done = subprocess.run(step, capture_output=True, text=True, check=False)
        assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-4000:]
    run = subprocess.run([str(build / "test_core"), "--gtest_brief=1"], capture_output=True,
                         text=True, check=False)
    assert run.returncode == 0, run.stdout[-6000:]
    return subprocess.run([str(build / "test_core"), "--gtest_list_tests"], capture_output=True,
                          text=True, check=True).stdout


def compile_and_run_core_tests(robot_dir: Path, name: str, tmp_path: Path) -> str:
    """Generate `robot_dir` (it must be valid), build its core GoogleTests with the flags of
    tests/cpp/core_tests (-Werror) and run them; returns --gtest_list_tests."""
    if shutil.which("cmake") is None:
        pytest.skip("cmake is not installed")
    return build_and_run_core_tests(generate_package(robot_dir, name, tmp_path), tmp_path)


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of `mulinex-gen argv...` in-process."""
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 2
    out, err = capsys.readouterr()
    return code, out, err
