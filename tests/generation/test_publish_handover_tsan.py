"""The hand-over of the state topics (core/publish_handover.hpp) under ThreadSanitizer.

The generated test/test_publish_handover.cpp of one example runs its ring under a
concurrent reader (no snapshot lost or torn, in order, the last delivered); here it is built
with -fsanitize=thread, so that a data race between update()'s writer and the publisher
thread's reader fails the run even where the values happen to come out whole. A mutant whose
writer takes one slot more than the ring has (the one the reader holds) must fail it: the check
can fail.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
from generation_support import package_dir

pytestmark = pytest.mark.cpp

ROBOT = "omnicar"
FLAGS = ("-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wconversion", "-Wshadow",
         "-O1", "-g", "-fsanitize=thread")


def _build_and_run(include: Path, package: Path, work: Path) -> subprocess.CompletedProcess[str]:
    compiler = shutil.which("g++")
    if compiler is None:
        pytest.skip("no C++ compiler")
    binary = work / "test_publish_handover"
    built = subprocess.run([compiler, *FLAGS, f"-I{include}", f"-I{package / 'include'}",
                            f"-I{package / 'test'}",
                            str(package / "test" / "test_publish_handover.cpp"),
                            "-lgtest", "-lgtest_main", "-pthread", "-o", str(binary)],
                           capture_output=True, text=True, check=False)
    if built.returncode != 0 and "tsan" in built.stderr.lower():
        pytest.skip("the toolchain has no ThreadSanitizer: " + built.stderr[-500:])
    assert built.returncode == 0, built.stderr[-4000:]
    return subprocess.run([str(binary), "--gtest_brief=1"], capture_output=True, text=True,
                          check=False, env={"TSAN_OPTIONS": "halt_on_error=1"})


def test_the_handover_has_no_race_under_a_concurrent_reader(tmp_path: Path) -> None:
    package = package_dir(ROBOT)
    run = _build_and_run(package / "include", package, tmp_path)
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-4000:]
    assert "ThreadSanitizer" not in run.stderr


def test_a_writer_that_fills_the_readers_slot_fails(tmp_path: Path) -> None:
    package = package_dir(ROBOT)
    name = package.name
    mutant = tmp_path / "include"
    shutil.copytree(package / "include", mutant)
    header = mutant / name / "core" / "publish_handover.hpp"
    text = header.read_text(encoding="utf-8")
    full = "released_.load(std::memory_order_acquire) < N ?"
    assert text.count(full) == 1
    header.write_text(text.replace(full, "released_.load(std::memory_order_acquire) <= N ?"),
                      encoding="utf-8")
    run = _build_and_run(mutant, package, tmp_path)
    assert run.returncode != 0, run.stdout[-2000:]
