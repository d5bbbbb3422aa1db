"""The generated GoogleTest of every robot's ROS-free core compiles warning-free and passes,
also under AddressSanitizer + UndefinedBehaviorSanitizer.

generated/<robot>/<robot>_controller/test/test_*.cpp (one file per core concept) are built into
one binary against the package's
include/ with tests/cpp/core_tests/CMakeLists.txt (C++17, -Wall -Wextra -Wpedantic -Werror
-Wconversion -Wshadow, GTest::gtest_main), once plain and once sanitized, in
tmp_path_factory folders. All builds run up front, two at a time (the machines have 2 cores),
and every test binary reports through --gtest_output=json: the run must exit 0 with zero
failures and run exactly the TEST()s of those files, so a test cannot silently vanish.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest
from generation_support import CPP_REPORT, CPP_WALL, ROBOT_NAMES, ROOT, package_dir

pytestmark = pytest.mark.cpp

PROJECT = ROOT / "tests" / "cpp" / "core_tests"
WORKERS = 2
VARIANTS = {
    "plain": ["-DSANITIZE=OFF"],
    "sanitized": ["-DSANITIZE=ON"],
}
SANITIZER_ENV = {
    "ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1",
    "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1",
}
TEST_MACRO = re.compile(r"^[ \t]*(TEST|TEST_F)[ \t]*\([ \t]*(\w+)[ \t]*,[ \t]*(\w+)[ \t]*\)",
                        re.MULTILINE)
OTHER_MACROS = re.compile(r"\b(TEST_P|TYPED_TEST|TYPED_TEST_P|INSTANTIATE_\w+)\s*\(")


@dataclass(frozen=True)
class Build:
    binary: Path | None  # None when configure or build failed
    log: str
    seconds: float


def expected_tests(robot: str) -> list[str]:
    """`Suite.Name` of every TEST()/TEST_F() in the robot's test/test_*.cpp, in file order."""
    files = sorted(f for f in (package_dir(robot) / "test").glob("test_*.cpp")
                   if not f.name.startswith("test_load_"))  # the ROS test of the plugin
    text = "\n".join(f.read_text(encoding="utf-8") for f in files)
    assert not OTHER_MACROS.search(text), (
        "the core tests use parametrised/typed tests; count their instances here")
    names = [f"{suite}.{name}" for _, suite, name in TEST_MACRO.findall(text)]
    assert len(names) == len(re.findall(r"\bTEST(?:_F)?\s*\(", text)), (
        "a TEST( macro this test cannot parse")
    assert len(set(names)) == len(names), "duplicate test names"
    return names


def _run(cmd: list[str], log: list[str]) -> bool:
    log.append("$ " + " ".join(cmd))
    result = subprocess.run(cmd, capture_output=True, text=True, check=False)
    log.append(result.stdout + result.stderr)
    return result.returncode == 0


def build(name: str, package: Path, variant: str, root: Path) -> Build:
    started = time.monotonic()
    cmake = shutil.which("cmake")
    if cmake is None:
        return Build(None, "cmake is not installed", 0.0)
    folder = root / f"{name}-{variant}"
    generator = ["-G", "Ninja"] if shutil.which("ninja") else []
    log: list[str] = []
    ok = _run([cmake, "-S", str(PROJECT), "-B", str(folder), *generator,
               f"-DPACKAGE_DIR={package}", *VARIANTS[variant]], log) \
        and _run([cmake, "--build", str(folder), "--parallel", "2"], log)
    binary = folder / "test_core"
    return Build(binary if ok and binary.is_file() else None, "\n".join(log),
                 time.monotonic() - started)


# Self-tests of the harness: a warning must fail the build, the sanitizers must fire.
META_WARNING = """#include <gtest/gtest.h>
TEST(Meta, Warnings) {
  double d = 2.5;
  int narrowed = d;
  int shadowed = 1;
  { int shadowed = narrowed; EXPECT_EQ(shadowed, 2); }
  EXPECT_EQ(shadowed, 1);
}
"""
META_SANITIZER = """#include <gtest/gtest.h>
#include <climits>
#include <cstddef>
#include <vector>
TEST(Meta, SignedOverflow) { volatile int x = INT_MAX; EXPECT_NE(x + 1, 0); }
TEST(Meta, HeapOverflow) {
  std::vector<int> v(3);
  volatile std::size_t i = 3;
  EXPECT_EQ(v.data()[i], 0);
}
TEST(Meta, Leak) { EXPECT_NE(new int[4], nullptr); }
"""
META = {"meta_warning": ("plain", META_WARNING), "meta_sanitizer": ("sanitized", META_SANITIZER)}


def meta_package(root: Path, name: str, source: str) -> Path:
    package = root / name
    (package / "include").mkdir(parents=True)
    (package / "test").mkdir()
    (package / "test" / "test_meta.cpp").write_text(source, encoding="utf-8")
    return package


@pytest.fixture(scope="session")
def core_builds(tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str], Build]:
    """Every (robot, variant) and the two harness self-tests, WORKERS builds at a time."""
    root = tmp_path_factory.mktemp("core_tests")
    jobs = [(robot, package_dir(robot), variant) for robot in ROBOT_NAMES for variant in VARIANTS]
    jobs += [(name, meta_package(root, name, source), variant)
             for name, (variant, source) in META.items()]
    started = time.monotonic()
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        builds = list(pool.map(lambda job: build(job[0], job[1], job[2], root), jobs))
    CPP_WALL.update(builds=time.monotonic() - started, jobs=len(jobs), workers=WORKERS)
    return {(name, variant): b for (name, _, variant), b in zip(jobs, builds, strict=True)}


def run_tests(binary: Path, variant: str, *args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("GTEST_", "ASAN_", "UBSAN_"))}
    if variant == "sanitized":
        env.update(SANITIZER_ENV)
    return subprocess.run([str(binary), *args], capture_output=True, text=True, env=env,
                          timeout=300, check=False)


def test_every_robot_has_core_tests() -> None:
    for robot in ROBOT_NAMES:
        assert len(expected_tests(robot)) >= 10, robot


def test_harness_fails_the_build_on_warnings(
        core_builds: dict[tuple[str, str], Build]) -> None:
    built = core_builds[("meta_warning", "plain")]
    assert built.binary is None
    assert "[-Werror=float-conversion]" in built.log
    assert "[-Werror=shadow]" in built.log


@pytest.mark.parametrize(("test", "report"), [
    ("Meta.SignedOverflow", "runtime error: signed integer overflow"),
    ("Meta.HeapOverflow", "ERROR: AddressSanitizer: heap-buffer-overflow"),
    ("Meta.Leak", "ERROR: LeakSanitizer: detected memory leaks"),
])
def test_harness_sanitizers_fire(test: str, report: str,
                                 core_builds: dict[tuple[str, str], Build]) -> None:
    built = core_builds[("meta_sanitizer", "sanitized")]
    assert built.binary is not None, built.log
    result = run_tests(built.binary, "sanitized", f"--gtest_filter={test}")
    assert result.returncode != 0
    assert report in result.stderr


@pytest.mark.parametrize("variant", sorted(VARIANTS))
@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_core_tests_pass(robot: str, variant: str, core_builds: dict[tuple[str, str], Build],
                         tmp_path: Path) -> None:
    built = core_builds[(robot, variant)]
    if built.binary is None:
        pytest.fail(f"building the {robot} core tests ({variant}) failed:\n{built.log}",
                    pytrace=False)
    report = tmp_path / "gtest.json"
    started = time.monotonic()
    result = run_tests(built.binary, variant, f"--gtest_output=json:{report}")
    seconds = time.monotonic() - started
    output = result.stdout + result.stderr
    assert result.returncode == 0, f"{robot} core tests ({variant}) exited " \
        f"{result.returncode}:\n{output}"
    for marker in ("runtime error:", "AddressSanitizer", "LeakSanitizer"):
        assert marker not in output, output

    data = json.loads(report.read_text(encoding="utf-8"))
    ran = [f"{suite['name']}.{case['name']}" for suite in data["testsuites"]
           for case in suite["testsuite"]]
    expected = expected_tests(robot)
    assert (data["tests"], data["failures"], data["disabled"], data["errors"]) == \
        (len(expected), 0, 0, 0)
    assert sorted(ran) == sorted(expected)
    for suite in data["testsuites"]:
        for case in suite["testsuite"]:
            assert (case["status"], case["result"], case.get("failures")) == \
                ("RUN", "COMPLETED", None), case
    CPP_REPORT.setdefault(robot, {})[variant] = (len(ran), built.seconds, seconds)
