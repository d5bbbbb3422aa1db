"""Property, sanitizer and allocation checks of every generated controller core (C++, no ROS).

tests/cpp/properties/ holds one generic harness (core_properties.cpp) compiled once per robot
against generated/<robot>/<robot>_controller/include/<robot>_controller/core.hpp, and an
allocation check (alloc_count.cpp). Here they are built with CMake (C++17, -O2, -Wall -Wextra
-Wpedantic -Werror) in tmp_path_factory folders and run:

* the property harness with a fixed seed, MULINEX_PROPERTY_SEQUENCES (default 100,000) random
  event sequences split evenly over the robots, every invariant checked every cycle;
* deliberately broken copies of the cores ("mutants"): the harness must fail, name the broken
  invariant, and its printed replay command must reproduce the failure;
* the known core bugs (--explore): expected failures until the template is fixed;
* the harness and each generated core GoogleTest (test/test_*.cpp) under ASan + UBSan;
* the allocation check: 0 allocations in 10,000 update() cycles per robot.

See README.md in this directory for longer runs.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest
from core_properties_support import note

pytestmark = pytest.mark.cpp

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "tests" / "cpp" / "properties"
GENERATED = ROOT / "generated"
CORES = {
    core.parents[3].name: core
    for core in sorted(GENERATED.glob("*/*_controller/include/*_controller/core.hpp"))
    if core.parents[2].name == f"{core.parents[3].name}_controller"
}
ROBOTS = sorted(CORES)
JOBS = max(1, min(os.cpu_count() or 1, 4))


def _env_int(name: str, default: int) -> int:
    value = os.environ.get(name, "")
    return int(value, 0) if value.strip() else default


SEED = _env_int("MULINEX_PROPERTY_SEED", 20240611)
TOTAL_SEQUENCES = _env_int("MULINEX_PROPERTY_SEQUENCES", 100_000)
PER_ROBOT = math.ceil(TOTAL_SEQUENCES / max(1, len(ROBOTS)))
SANITIZED_SEQUENCES = _env_int("MULINEX_PROPERTY_SANITIZED_SEQUENCES", 2_000)  # per robot
SANITIZER_ENV = {
    "ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1:abort_on_error=0",
    "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1",
}
SANITIZER_REPORT = re.compile(r"ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:")
SUMMARY = re.compile(
    r"^PROPERTIES robot=(?P<robot>\w+) seed=(?P<seed>\d+) sequences=(?P<sequences>\d+) "
    r"cycles=(?P<cycles>\d+) failed_sequences=(?P<failed>\d+)$",
    re.MULTILINE,
)
TRANSITIONS = re.compile(r"\b([IAH])->([IAH])=(\d+)")
ALLOC = re.compile(
    r"^ALLOC robot=(?P<robot>\w+) cycles=(?P<cycles>\d+) new=(?P<new>\d+) malloc=(?P<malloc>\d+) "
    r"free=(?P<free>\d+) control_new=(?P<cnew>\d+) control_malloc=(?P<cmalloc>\d+)$",
    re.MULTILINE,
)
FAILURE = re.compile(r"^FAIL robot=\w+ seed=\d+ sequence=\d+ cycle=\d+ invariant=(\w+):",
                     re.MULTILINE)
REPLAY = re.compile(
    r"replay: core_properties_(\w+) (--seed \d+ --first \d+ --sequences 1 --trace.*)$",
    re.MULTILINE,
)


def core_text(robot: str) -> str:
    return CORES[robot].read_text(encoding="utf-8")


def has_homing(robot: str) -> bool:
    return "void start_homing(" in core_text(robot)


def has_twist(robot: str) -> bool:
    return "bool has_twist" in core_text(robot)


@dataclass(frozen=True)
class Run:
    returncode: int
    output: str
    seconds: float

    def describe(self) -> str:
        tail = self.output if len(self.output) < 20_000 else "...\n" + self.output[-20_000:]
        return f"exit {self.returncode} after {self.seconds:.1f} s\n{tail}"


def run(cmd: list[str], *, env: dict[str, str] | None = None, timeout: float = 3600) -> Run:
    started = time.monotonic()
    result = subprocess.run(cmd, capture_output=True, text=True, check=False, timeout=timeout,
                            env={**os.environ, **(env or {})})
    return Run(result.returncode, result.stdout + result.stderr, time.monotonic() - started)


def cmake_build(folder: Path, options: list[str], section: str) -> Path:
    cmake = shutil.which("cmake")
    if cmake is None:
        pytest.fail("cmake is not installed (the C++ property tests need cmake, g++ and GTest)",
                    pytrace=False)
    generator = ["-G", "Ninja"] if shutil.which("ninja") else []
    started = time.monotonic()
    configure = run([cmake, "-S", str(SOURCE), "-B", str(folder), *generator,
                     f"-DGENERATED_DIR={GENERATED}", *options])
    if configure.returncode != 0:
        pytest.fail("cmake configure failed:\n" + configure.describe(), pytrace=False)
    build = run([cmake, "--build", str(folder), "--parallel", str(JOBS)])
    if build.returncode != 0:
        pytest.fail("cmake build failed:\n" + build.describe(), pytrace=False)
    note(section, f"configure + build: {time.monotonic() - started:.1f} s ({JOBS} jobs)")
    return folder


def run_parallel(commands: dict[str, tuple[list[str], dict[str, str] | None]]) -> dict[str, Run]:
    with ThreadPoolExecutor(max_workers=JOBS) as pool:
        futures = {key: pool.submit(run, cmd, env=env) for key, (cmd, env) in commands.items()}
        return {key: future.result() for key, future in futures.items()}


# ---------------------------------------------------------------------------------------------
# Deliberately broken cores: (robot, [(file, anchor, old, new)], the invariant that must fail).
# `file` is a header of the generated core (include/<pkg>/...); each `old` must occur after its
# `anchor` in it (the first occurrence is replaced), so a template change that moves the code
# fails here loudly instead of testing nothing.
@dataclass(frozen=True)
class Mutant:
    robot: str
    edits: tuple[tuple[str, str, str, str], ...]
    invariant: str


MUTANTS: dict[str, Mutant] = {
    "inactive_kd_scale_0": Mutant(
        "omniquad",
        (("core.hpp", "static void write_inactive(", "out.kd_scale[i] = 1.0;",
          "out.kd_scale[i] = 0.0;"),),
        "inactive_released",
    ),
    "emergency_ignored_in_homing": Mutant(
        "omniquad",
        (("core.hpp", "void apply_requests(", "if (decide_emergency(true, mode_).success) {",
          "if (mode_ != Mode::kHoming && decide_emergency(true, mode_).success) {"),),
        "emergency_stops",
    ),
    "homing_ends_at_qm": Mutant(
        "quadruped",
        (("core/homing.hpp", "bool sample(", "position[j] = done ? p.homing_qf[j]",
          "position[j] = done ? p.homing_qm[j]"),),
        "homing_ends_at_qf",
    ),
    "deadline_off_by_one": Mutant(
        "skidsteer",
        (("core.hpp", "void apply_twist(",
          "counters_.consecutive_deadline_misses >= config_.params.deadline_misses_to_inactive",
          "counters_.consecutive_deadline_misses > config_.params.deadline_misses_to_inactive"),),
        "model_mode",
    ),
    "activate_interrupts_homing": Mutant(
        "omniquad",
        (("core.hpp", "void apply_requests(",
          "(requests & kRequestActivate) != 0U && decide_activate(true, mode_).success",
          "(requests & kRequestActivate) != 0U &&\n"
          "        (mode_ == Mode::kHoming || decide_activate(true, mode_).success)"),),
        "transition_diagram",
    ),
    "stale_ignores_clock_jump_back": Mutant(
        "skidsteer",
        (("core.hpp", "bool twist_is_stale(", "return !(age >= 0.0 && age <= limit);",
          "return !(age <= limit);"),),
        "stale_twist_stops_wheels|counters",  # the stale-cycle counter may notice first
    ),
    "twist_unclamped": Mutant(
        "omnicar",
        (("core.hpp", "Twist clamped(const Twist & t) const",
          "clamp(t.vx, -p.twist_limit_x, p.twist_limit_x)",
          "t.vx"),),
        "wheel_rate_bound",
    ),
    "alloc_in_update": Mutant(
        "quadruped",
        (("core.hpp", "#define ", "#include <array>", "#include <array>\n#include <vector>"),
         ("core.hpp", "void update(double now,", "sanitize(measured);",
          "sanitize(measured);\n    std::vector<double> scratch(kNumMotors, 0.0);\n"
          "    last_.position[0] += scratch[kNumMotors - 1];")),
        "alloc",
    ),
}


def write_mutant(name: str, mutant: Mutant, root: Path) -> str:
    """The mutated copy of a core's include/ tree; returns the CMake MUTANTS entry."""
    package = f"{mutant.robot}_controller"
    include = root / name / "include"
    shutil.copytree(CORES[mutant.robot].parents[1], include)
    for file, anchor, old, new in mutant.edits:
        path = include / package / file
        text = path.read_text(encoding="utf-8")
        at = text.find(anchor)
        assert at >= 0, f"{name}: anchor {anchor!r} not in {package}/{file}"
        where = text.find(old, at)
        assert where >= 0, f"{name}: {old!r} not after {anchor!r} in {package}/{file}"
        path.write_text(text[:where] + new + text[where + len(old):], encoding="utf-8")
    return f"{name}|{package}|{include}"


# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def plain_build(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Every robot's harness and allocation check, plus the mutants, at -O2."""
    assert ROBOTS, f"no generated cores under {GENERATED}"
    mutants = tmp_path_factory.mktemp("mutants")
    entries = [write_mutant(name, m, mutants) for name, m in MUTANTS.items()]
    return cmake_build(tmp_path_factory.mktemp("build"), [f"-DMUTANTS={';'.join(entries)}"],
                       "core properties: plain build")


@pytest.fixture(scope="module")
def sanitized_build(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Every robot's harness and generated core GoogleTests under ASan + UBSan."""
    return cmake_build(tmp_path_factory.mktemp("build-sanitized"),
                       ["-DSANITIZE=ON", "-DCORE_TESTS=ON"], "core properties: sanitized build")


@pytest.fixture(scope="module")
def property_runs(plain_build: Path) -> dict[str, Run]:
    """The default property run of every robot, JOBS at a time."""
    started = time.monotonic()
    runs = run_parallel({
        robot: ([str(plain_build / f"core_properties_{robot}"), "--seed", str(SEED),
                 "--sequences", str(PER_ROBOT)], None)
        for robot in ROBOTS
    })
    wall = time.monotonic() - started
    total_sequences = total_cycles = 0
    for robot, result in runs.items():
        match = SUMMARY.search(result.output)
        if match:
            total_sequences += int(match["sequences"])
            total_cycles += int(match["cycles"])
            note("core properties: runs", f"{robot:<10} {match['sequences']:>9} sequences "
                 f"{match['cycles']:>11} cycles  {result.seconds:6.1f} s  exit {result.returncode}")
    note("core properties: runs", f"{'total':<10} {total_sequences:>9} sequences "
         f"{total_cycles:>11} cycles  {wall:6.1f} s wall clock, seed {SEED}, {JOBS} at a time")
    return runs


@pytest.fixture(scope="module")
def mutant_runs(plain_build: Path) -> dict[str, Run]:
    commands: dict[str, tuple[list[str], dict[str, str] | None]] = {}
    for name in MUTANTS:
        if name.startswith("alloc_"):
            commands[name] = ([str(plain_build / f"alloc_count_mutant_{name}")], None)
        else:
            commands[name] = ([str(plain_build / f"core_properties_mutant_{name}"), "--seed",
                               str(SEED), "--sequences", "20000", "--max-failures", "1"], None)
    return run_parallel(commands)


def parse_summary(result: Run, robot: str) -> re.Match[str]:
    match = SUMMARY.search(result.output)
    assert match is not None, "no PROPERTIES summary line:\n" + result.describe()
    assert match["robot"] == robot
    return match


# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("robot", ROBOTS)
def test_property_run_holds_every_invariant(robot: str, property_runs: dict[str, Run]) -> None:
    result = property_runs[robot]
    assert result.returncode == 0, result.describe()
    match = parse_summary(result, robot)
    assert int(match["seed"]) == SEED
    assert int(match["sequences"]) == PER_ROBOT
    assert int(match["failed"]) == 0
    assert int(match["cycles"]) >= 20 * PER_ROBOT  # each sequence has 20..200 cycles
    # The sequences reach every edge of the diagram this robot has.
    edges = {(a, b): int(n) for a, b, n in TRANSITIONS.findall(result.output)}
    expected = {("I", "A"), ("A", "I")}
    if has_homing(robot):
        expected |= {("I", "H"), ("A", "H"), ("H", "A"), ("H", "I")}
    for edge in sorted(expected):
        assert edges.get(edge, 0) > 0, f"no {edge[0]}->{edge[1]} transition:\n{result.output}"
    if not has_homing(robot):
        assert not any(n for (a, b), n in edges.items() if "H" in (a, b)), result.output
    if has_twist(robot):
        stops = re.search(r"deadline_stops (\d+)", result.output)
        assert stops is not None and int(stops[1]) > 0, result.output


def test_property_run_total(property_runs: dict[str, Run]) -> None:
    counted = sum(int(parse_summary(r, robot)["sequences"]) for robot, r in property_runs.items())
    assert counted >= TOTAL_SEQUENCES
    if "MULINEX_PROPERTY_SEQUENCES" not in os.environ:
        assert counted >= 100_000


def test_same_seed_same_sequences(plain_build: Path) -> None:
    robot = "omniquad" if "omniquad" in ROBOTS else ROBOTS[0]
    binary = str(plain_build / f"core_properties_{robot}")
    first = run([binary, "--seed", "99", "--sequences", "300"])
    again = run([binary, "--seed", "99", "--sequences", "300"])
    other = run([binary, "--seed", "100", "--sequences", "300"])
    assert first.returncode == again.returncode == other.returncode == 0, first.describe()
    assert first.output == again.output
    assert first.output.splitlines()[1:] != other.output.splitlines()[1:]


@pytest.mark.parametrize("name", [n for n in MUTANTS if not n.startswith("alloc_")])
def test_harness_catches_a_broken_core(name: str, mutant_runs: dict[str, Run],
                                       plain_build: Path) -> None:
    mutant = MUTANTS[name]
    result = mutant_runs[name]
    assert result.returncode == 1, result.describe()
    failed = FAILURE.findall(result.output)
    assert set(mutant.invariant.split("|")) & set(failed), result.describe()
    # The printed replay command reproduces the failure on its own.
    replay = REPLAY.search(result.output)
    assert replay is not None and replay[1] == mutant.robot, result.describe()
    again = run([str(plain_build / f"core_properties_mutant_{name}"), *replay[2].split()])
    assert again.returncode == 1, again.describe()
    assert set(mutant.invariant.split("|")) & set(FAILURE.findall(again.output)), \
        again.describe()


def test_alloc_check_catches_an_allocating_core(mutant_runs: dict[str, Run]) -> None:
    result = mutant_runs["alloc_in_update"]
    assert result.returncode == 1, result.describe()
    match = ALLOC.search(result.output)
    assert match is not None, result.describe()
    assert int(match["new"]) >= 10_000, result.describe()  # one vector per update()


# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("robot", ROBOTS)
def test_sanitized_property_run(robot: str, sanitized_build: Path) -> None:
    result = run([str(sanitized_build / f"core_properties_{robot}"), "--seed", str(SEED + 1),
                  "--sequences", str(SANITIZED_SEQUENCES)], env=SANITIZER_ENV)
    note("core properties: sanitized runs",
         f"{robot:<10} {SANITIZED_SEQUENCES} sequences  {result.seconds:6.1f} s  "
         f"exit {result.returncode}")
    assert result.returncode == 0, result.describe()
    assert not SANITIZER_REPORT.search(result.output), result.describe()
    assert int(parse_summary(result, robot)["sequences"]) == SANITIZED_SEQUENCES


@pytest.mark.parametrize("robot", ROBOTS)
def test_sanitized_generated_core_tests(robot: str, sanitized_build: Path) -> None:
    result = run([str(sanitized_build / f"test_core_{robot}")], env=SANITIZER_ENV)
    assert result.returncode == 0, result.describe()
    assert not SANITIZER_REPORT.search(result.output), result.describe()
    assert re.search(r"^\[  PASSED  \] \d+ tests?\.$", result.output, re.MULTILINE), result.output
    assert "[  FAILED  ]" not in result.output


# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("robot", ROBOTS)
def test_update_allocates_nothing(robot: str, plain_build: Path) -> None:
    result = run([str(plain_build / f"alloc_count_{robot}")])
    match = ALLOC.search(result.output)
    assert match is not None, result.describe()
    note("core properties: allocation check",
         f"{robot:<10} {match['cycles']} cycles: new {match['new']}, malloc {match['malloc']}, "
         f"free {match['free']} (controls counted: new {match['cnew']}, malloc {match['cmalloc']})")
    assert result.returncode == 0, result.describe()
    assert int(match["cycles"]) == 10_000
    assert (int(match["new"]), int(match["malloc"]), int(match["free"])) == (0, 0, 0)
    assert int(match["cnew"]) >= 1 and int(match["cmalloc"]) >= 1
