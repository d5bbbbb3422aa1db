"""Property, sanitizer and allocation checks of every generated controller core (C++, no ROS).

tests/cpp/properties/ holds one generic harness (core_properties.cpp) compiled once per robot
against generated/<robot>/<robot>_controller/include/<robot>_controller/core.hpp, and an
allocation check (alloc_count.cpp). Here they are built with CMake (C++17, -O2, -Wall -Wextra
-Wpedantic -Werror) in tmp_path_factory folders and run:

* the property harness with a fixed seed, MULINEX_PROPERTY_SEQUENCES (default 100,000) random
  event sequences split evenly over the robots, every invariant checked every cycle;
* that run takes every edge of each robot's diagram (modes x wheel modes x safety states) and
  reaches every cause behind them (deadline stops, emergencies in TRANSITION and DAMPING,
  stretched postures, each critical reading and strategy, recovery, timeouts);
* deliberately broken copies of the cores ("mutants"): the harness must fail, name the broken
  invariant, and its printed replay command must reproduce the failure;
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
EDGE = re.compile(r"(\w+)->(\w+)=(\d+)")
COUNT = re.compile(r"([a-z_]+) (\d+)")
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


FEATURE_FLAG = re.compile(r"inline constexpr bool (k\w+) = (true|false);")


def core_text(robot: str) -> str:
    """Every header of the robot's generated core (core.hpp and core/*.hpp)."""
    include = CORES[robot].parent
    return "".join(p.read_text(encoding="utf-8") for p in sorted(include.rglob("*.hpp")))


@dataclass(frozen=True)
class Features:
    """What a generated core has, read from its core/features.hpp (the generator's decisions)."""

    twist: bool
    postures: bool
    wheel_modes: bool
    safety: bool
    damping: bool  # a safety strategy on joints (damping / default_config)
    distributors: bool
    posture_kinematics: bool = False  # wheels.kinematics: posture
    pose_odometry: bool = False  # publish.odometry: pose

    @classmethod
    def of(cls, robot: str) -> Features:
        header = CORES[robot].parent / "core" / "features.hpp"
        flags = dict(FEATURE_FLAG.findall(header.read_text(encoding="utf-8")))
        return cls(
            twist=flags["kTwist"] == "true",
            postures=flags["kPostures"] == "true",
            wheel_modes=flags["kWheelModes"] == "true",
            safety=flags["kSafety"] == "true",
            damping=flags["kSafetyStrategy"] == "true",
            distributors="kNumDistributors = 0;" not in core_text(robot),
            posture_kinematics=flags["kPostureKinematics"] == "true",
            pose_odometry=flags["kPoseOdometry"] == "true",
        )


def edges(result: Run, line: str) -> dict[tuple[str, str], int]:
    """The `a->b=n` counts of one summary line ("transitions", "wheel_modes", "safety")."""
    match = re.search(rf"^  {line} (.*)$", result.output, re.MULTILINE)
    assert match is not None, f"no {line} line:\n{result.output}"
    return {(a, b): int(n) for a, b, n in EDGE.findall(match[1])}


def counts(result: Run, line: str) -> dict[str, int]:
    match = re.search(rf"^  {line} (.*)$", result.output, re.MULTILINE)
    assert match is not None, f"no {line} line:\n{result.output}"
    return {k: int(n) for k, n in COUNT.findall(match[1])}


def expected_edges(f: Features) -> dict[str, set[tuple[str, str]]]:
    """Every edge of the robot's diagram, per summary line."""
    modes = {("I", "A"), ("A", "I")}
    if f.postures:
        modes |= {("I", "T"), ("A", "T"), ("T", "A"), ("T", "I")}
    wheels = {("ik", "direct"), ("direct", "ik")} if f.wheel_modes else set()
    safety: set[tuple[str, str]] = set()
    if f.safety:
        safety = {("N", "W"), ("W", "N"), ("N", "C"), ("W", "C"), ("C", "S"), ("S", "N")}
        if f.damping:
            safety |= {("C", "D"), ("D", "S")}
    return {"transitions": modes, "wheel_modes": wheels, "safety": safety}


# Edges no core may take: a strategy only after CRITICAL, CRITICAL only from NORMAL/WARNING,
# recovery only to NORMAL, parameters never change during DAMPING.
IMPOSSIBLE_SAFETY_EDGES = {("N", "D"), ("N", "S"), ("W", "D"), ("W", "S"), ("C", "W"),
                           ("D", "N"), ("D", "W"), ("D", "C"), ("S", "W"), ("S", "C"),
                           ("S", "D")}


# CRITICAL is shown for its one cycle; the next one may already be NORMAL (the readings recovered
# at once, or the supervisor was switched off).
OPTIONAL_SAFETY_EDGES = {("C", "N")}


def expected_causes(f: Features) -> dict[str, list[str]]:
    """Counters of the summary that the CI run must make non-zero, per summary line."""
    causes = ["emergencies"]
    safety: list[str] = []
    if f.twist:
        causes += ["deadline_stops", "stream_stops"]
    if f.postures:
        causes += ["emergency_in_transition", "postures_completed", "postures_stretched"]
    if f.safety:
        causes.append("critical_stops")
        safety = ["critical_temperature", "critical_heartbeat", "critical_released", "recovered",
                  "switched_off"]
        if f.distributors:
            safety.append("critical_voltage")
        if f.damping:
            causes.append("emergency_aborts")
            safety += ["strategy_damping_done", "strategy_default_config_done"]
    timeouts = ["stale_twist_cycles", "filter_steps"] if f.twist else []
    if f.wheel_modes:
        timeouts.append("stale_wheel_command_cycles")
    if f.postures:
        timeouts.append("stale_reference_cycles")
    out = {"causes": causes, "safety_causes": safety, "timeouts": timeouts}
    if f.pose_odometry and f.twist:  # the measurement mirroring the command
        out["mirror"] = ["sequences", "cycles"]
    if f.posture_kinematics:  # (refused J's are rare on the omniquad: tested in C++ elsewhere)
        out["posture"] = ["evaluations", "fallbacks"]
    return out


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
# fails here loudly instead of testing nothing. `invariant` lists the names ("a|b") any of which
# the first failing cycle must report.
@dataclass(frozen=True)
class Mutant:
    robot: str
    edits: tuple[tuple[str, str, str, str], ...]
    invariant: str


MUTANTS: dict[str, Mutant] = {
    # ---- modes and emergency
    "inactive_kd_scale_0": Mutant(
        "omniquad",
        (("core.hpp", "static void write_inactive(", "out.kd_scale[i] = 1.0;",
          "out.kd_scale[i] = 0.0;"),),
        "inactive_released",
    ),
    "emergency_ignored_in_transition": Mutant(
        "omniquad",
        (("core.hpp", "void apply_requests(", "if ((requests & kRequestEmergency) != 0U) {",
          "if ((requests & kRequestEmergency) != 0U && mode_ != Mode::kTransition) {"),),
        "emergency_stops",
    ),
    "emergency_ignored_in_damping": Mutant(
        "quadruped",
        (("core/safety.hpp", "void emergency(",
          "if (safety == SafetyState::kCritical || safety == SafetyState::kDamping) {",
          "if (safety == SafetyState::kCritical) {"),),
        "emergency_stops",
    ),
    "emergency_ignored_in_the_critical_cycle": Mutant(  # the core before the fix of 54129b3
        "omniquad",
        (("core/safety.hpp", "void emergency(",
          "if (safety == SafetyState::kCritical || safety == SafetyState::kDamping) {",
          "if (safety == SafetyState::kDamping) {"),),
        "emergency_stops",
    ),
    "deadline_off_by_one": Mutant(
        "skidsteer",
        (("core/twist_filter.hpp", "bool step(",
          "counters.consecutive_deadline_misses < p.deadline_misses_to_inactive",
          "counters.consecutive_deadline_misses <= p.deadline_misses_to_inactive"),),
        "model_mode|counters",  # one miss late: INACTIVE late (inactive), stream_losses (stop)
    ),
    "odometry_euler": Mutant(  # the pose by Euler steps, not the exponential map (a control
        "omnicar",             # period turns by < 1e-2 rad: the series' branch)
        (("core/odometry.hpp", "inline ExpCoefficients exp_coefficients(",
          "k.b = th / 2.0 *", "k.b = 0.0 * th / 2.0 *"),),
        "mirrored_pose_is_the_twist_integral",
    ),
    "stream_loss_stop_keeps_the_filter": Mutant(  # stop must brake at once, not filter down
        "omnicar",
        (("core/twist_filter.hpp", "bool step(", "    filter_.reset();\n    return false;",
          "    return false;"),),
        "wheel_rates_follow_twist",
    ),
    "stream_loss_stop_deactivates": Mutant(
        "skidsteer",
        (("core/twist_filter.hpp", "bool step(",
          "if (p.on_stream_loss == StreamLoss::kInactive) {", "if (true) {"),),
        # stop behaving as inactive: the wheels of the model go on (stop resumes), the counts
        # of stale cycles and losses differ, or the mode does
        "model_mode|transition_diagram|counters|wheel_rates_follow_twist",
    ),
    "deadline_stop_during_transition": Mutant(
        "omniquad",
        (("core.hpp", "void step(",
          "mode_ == Mode::kActive && wheels_.mode() == WheelMode::kIk",
          "mode_ != Mode::kInactive && wheels_.mode() == WheelMode::kIk"),),
        "transition_diagram|model_mode",  # a transition ended by a loss: INACTIVE, not ACTIVE
    ),
    "deadline_stop_in_direct_mode": Mutant(
        "skidsteer",
        (("core.hpp", "void step(",
          "mode_ == Mode::kActive && wheels_.mode() == WheelMode::kIk", "mode_ == Mode::kActive"),),
        "transition_diagram|model_mode",  # activate + the stop in one cycle: no visible change
    ),
    # ---- postures
    "transition_not_stretched": Mutant(
        "quadruped",
        (("core/trajectory.hpp", "void start(", "duration_[k] = std::max(durations[k], needed);",
          "duration_[k] = durations[k] + 0.0 * needed;"),),
        "trajectory_rate_limit|strategy_follows_model",  # default_config moves the same way
    ),
    "transition_from_measured_in_active": Mutant(
        "omniquad",
        (("core/postures.hpp", "void start_from(", "from[j] = active ?",
          "from[j] = active && false ?"),),
        "transition_starts_where_it_stands",
    ),
    "posture_end_gains_swapped": Mutant(
        "omniquad",
        (("core/postures.hpp", "bool write(",
          "out.kp_scale[m] = done ? target.end_kp_scale : 1.0;",
          "out.kp_scale[m] = done ? target.end_kd_scale : 1.0;"),),
        "posture_ends_at_target",
    ),
    "posture_ends_at_its_waypoint": Mutant(
        "omniquad",
        (("core/trajectory.hpp", "bool sample(", "position = knots_[segments_];",
          "position = knots_[segments_ > 1 ? 1 : segments_];"),),
        "posture_ends_at_target",
    ),
    "wheels_driven_during_transition": Mutant(
        "omniquad",
        (("core.hpp", "void write_transition(",
          "write_wheels_held(transition_.locks_wheels(), out);",
          "write_active_wheels(now, out);"),),
        "transition_wheels_held",
    ),
    "config_applied_during_transition": Mutant(
        "quadruped",
        (("core.hpp", "void apply_config(", "const bool moving = mode_ == Mode::kTransition ||",
          "const bool moving = false ||"),),
        "config_applied_outside_motion",
    ),
    "reference_timeout_ignored": Mutant(
        "quadruped",
        (("core/references.hpp", "if (reference_stale) {", "targets_.velocity.fill(0.0);",
          "(void)targets_;"),),
        "joint_commands_follow_reference",
    ),
    # ---- wheels: twist, filter, direct commands
    "twist_unclamped": Mutant(
        "omnicar",
        (("core/twist_filter.hpp", "inline Twist clamp_twist(",
          "clamp(t.vx, -p.twist_limit_x, p.twist_limit_x)", "t.vx"),),
        "wheel_rate_bound|wheel_rates_follow_twist",
    ),
    "saturation_clamps_each_wheel": Mutant(
        "omnicar",
        (("core/wheel_saturation.hpp", "inline double saturate(",
          "saturation_scale(p, rates, binding)", "1.0"),),
        "wheel_rates_follow_twist|direct_wheels_follow_commands",
    ),
    "filter_not_reset_on_activation": Mutant(
        "omnicar",
        (("core/twist_filter.hpp", "void activate(", "filter_.reset();", "(void)filter_;"),),
        "wheel_rates_follow_twist",
    ),
    "stale_ignores_clock_jump_back": Mutant(
        "skidsteer",
        (("core/twist_filter.hpp", "bool stale(",
          "return !(age >= 0.0 && age <= p.wheels_reference_timeout);",
          "return !(age <= p.wheels_reference_timeout);"),),
        "stale_twist_stops_wheels|wheel_rates_follow_twist|counters",
    ),
    "direct_command_applied_when_inactive": Mutant(
        "omnicar",
        (("core/wheel_commands.hpp", "stamped in every state", "if (mode == Mode::kActive) {",
          "if (true || mode == Mode::kActive) {"),),
        "direct_wheels_follow_commands",
    ),
    # ---- safety supervisor
    "critical_leaves_the_mode": Mutant(
        "quadruped",
        (("core.hpp", "bool write_safety(", "mode_ = Mode::kInactive;", "(void)mode_;"),),
        "critical_forces_inactive",
    ),
    "activation_allowed_in_warning": Mutant(
        "omnicar",
        (("core/state_machine.hpp", "constexpr Reply decide_activate(",
          "if (safety != SafetyState::kNormal) {",
          "if (safety != SafetyState::kNormal && safety != SafetyState::kWarning) {"),),
        "activation_only_from_normal",
    ),
    "warm_up_one_sample_short": Mutant(
        "omnicar",
        (("core/safety.hpp", "SafetyState sample(", "if (samples_ <= p.ema_window_samples) {",
          "if (samples_ < p.ema_window_samples) {"),),
        "model_safety_state",
    ),
    "heartbeat_never_lost": Mutant(
        "omniquad",
        (("core/safety.hpp", "bool heartbeat_lost(",
          "return p.heartbeat_timeout > 0.0 && heartbeat_received_ &&",
          "return false && p.heartbeat_timeout > 0.0 && heartbeat_received_ &&"),),
        "model_safety_state",
    ),
    "damping_keeps_full_stiffness": Mutant(
        "quadruped",
        (("core/safety.hpp", "class CriticalStrategyRun",
          "kp_scale = 0.5 * (1.0 + std::cos(kPi * s));", "kp_scale = 1.0 + 0.0 * s;"),),
        "strategy_follows_model",
    ),
    "stopped_holds_the_joints": Mutant(
        "quadruped",
        (("core/safety.hpp", "SafetyAction act(",
          "case SafetyState::kStopped:\n        return SafetyAction::kRelease;",
          "case SafetyState::kStopped:\n        return SafetyAction::kStrategy;"),),
        "stopped_released|inactive_released",
    ),
    # ---- wheel kinematics that follow the legs (wheels.kinematics: posture)
    "posture_never_reevaluated": Mutant(
        "omniquad",
        (("core/posture_tracking.hpp", "void step(",
          "if (posture_moved(q, evaluated_q_) || p.wheel_rad != evaluated_radius_) {",
          "if (false && posture_moved(q, evaluated_q_)) {"),),
        "wheel_rates_follow_twist|wheel_rate_bound|counters",
    ),
    "posture_fallback_ignored": Mutant(
        "omniquad",
        (("core/posture_tracking.hpp", "void step(",
          "q[j] = legs_invalid_ ? commanded_legs_[j] : measured.position[kNumWheels + j];",
          "q[j] = measured.position[kNumWheels + j];"),),
        "wheel_rates_follow_twist|wheel_rate_bound|counters",
    ),
    # ---- the allocation check
    "alloc_in_update": Mutant(
        "quadruped",
        (("core.hpp", "#define ", "#include <array>", "#include <array>\n#include <vector>"),
         ("core.hpp", "void update(double now,", "sanitize(measured);",
          "sanitize(measured);\n    std::vector<double> scratch(kNumMotors, 0.0);\n"
          "    input().position[0] += scratch[kNumMotors - 1];")),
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


@pytest.mark.parametrize("robot", ROBOTS)
def test_property_run_takes_every_edge(robot: str, property_runs: dict[str, Run]) -> None:
    """Every edge of the robot's diagram (modes x wheel modes x safety states) was taken, and
    none that no diagram has."""
    result = property_runs[robot]
    features = Features.of(robot)
    for line, expected in expected_edges(features).items():
        taken = edges(result, line)
        missing = sorted(e for e in expected if taken.get(e, 0) == 0)
        assert not missing, f"{line}: edges never taken {missing}:\n{result.output}"
        allowed = expected | (OPTIONAL_SAFETY_EDGES if line == "safety" else set())
        foreign = sorted(e for e, n in taken.items() if n > 0 and e not in allowed)
        assert not foreign, f"{line}: edges this robot does not have {foreign}:\n{result.output}"
    assert not {e for e, n in edges(result, "safety").items() if n} & IMPOSSIBLE_SAFETY_EDGES


@pytest.mark.parametrize("robot", ROBOTS)
def test_property_run_reaches_every_cause(robot: str, property_runs: dict[str, Run]) -> None:
    """The events behind the edges happened: deadline stops, emergencies in TRANSITION and in
    DAMPING, stretched postures, each critical reading and strategy, recovery, timeouts."""
    result = property_runs[robot]
    for line, names in expected_causes(Features.of(robot)).items():
        seen = counts(result, line)
        never = [n for n in names if seen.get(n, 0) == 0]
        assert not never, f"{line}: never {never}:\n{result.output}"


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
    where = re.search(r"^FAIL robot=\w+ seed=\d+ (sequence=\d+ cycle=\d+)", result.output, re.M)
    note("core properties: mutants", f"{name:<40} {mutant.robot:<10} "
         f"{'|'.join(sorted(set(failed)))}  ({where[1] if where else '?'})")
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
