#!/usr/bin/env python3
"""Run every mulinex-gen benchmark, print a table and write benchmarks/results.json.

  python benchmarks/run.py                  # everything (about 10-15 minutes)
  python benchmarks/run.py --quick          # fewer repetitions / variants (a smoke run)
  python benchmarks/run.py --only control   # or: --only generation

Control loop: builds benchmarks/control_loop with CMake (Google Benchmark from Debian's
libbenchmark-dev, installed with apt-get when missing and running as root), checks that the
generated, generic and minimal controllers write equal commands on a long randomized input
sequence, then times one control cycle of each (pinned to one CPU with taskset when available),
counts heap allocations per cycle, and counts instructions per cycle with callgrind (valgrind),
with a per-line breakdown of the generated omniquad cycle.

Generation: benchmarks/generation.py (fresh-process fleet generate/check, N synthetic variants
in one process, peak RSS, probes and profiles of the avoidable costs).
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
BUILD = HERE / "build" / "control_loop"
RESULTS = HERE / "results.json"

TARGETS = {"generic_over_generated_min": 50.0, "generated_over_minimal_max": 1.25,
           "fleet_generate_s": 2.0, "fleet_check_s": 1.5, "variants_1000_s": 30.0}


class BenchError(Exception):
    pass


def say(text: str) -> None:
    print(text, flush=True)


# ---- prerequisites --------------------------------------------------------------------------

def _have_benchmark() -> bool:
    return any(Path(p).exists() for p in (
        "/usr/lib/x86_64-linux-gnu/cmake/benchmark/benchmarkConfig.cmake",
        "/usr/lib/aarch64-linux-gnu/cmake/benchmark/benchmarkConfig.cmake",
        "/usr/lib/cmake/benchmark/benchmarkConfig.cmake",
        "/usr/local/lib/cmake/benchmark/benchmarkConfig.cmake")) or bool(
        list(Path("/usr/lib").glob("*/cmake/benchmark/benchmarkConfig.cmake")))


def ensure_prerequisites() -> None:
    """cmake, a C++ compiler and Google Benchmark; apt-get install them when missing (as root)."""
    missing = [p for p, ok in (("cmake", shutil.which("cmake")), ("g++", shutil.which("c++")),
                               ("libbenchmark-dev", _have_benchmark())) if not ok]
    if not missing:
        return
    apt = shutil.which("apt-get")
    if apt is None or os.geteuid() != 0:
        raise BenchError(f"missing {', '.join(missing)}: install them (Debian/Ubuntu: "
                         f"sudo apt-get install cmake g++ libbenchmark-dev) and run again")
    packages = ["cmake" if m == "cmake" else "g++" if m == "g++" else m for m in missing]
    say(f"installing {' '.join(packages)} with apt-get")
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    if subprocess.run([apt, "install", "-y", "-q", *packages], env=env).returncode != 0:
        subprocess.run([apt, "update", "-q"], env=env, check=False)
        if subprocess.run([apt, "install", "-y", "-q", *packages], env=env).returncode != 0:
            raise BenchError(f"apt-get could not install {' '.join(packages)}")
    if not _have_benchmark():
        raise BenchError("libbenchmark-dev is installed but CMake's benchmarkConfig.cmake "
                         "was not found")


def machine() -> tuple[str, dict[str, Any]]:
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    os_name = platform.system()
    try:
        for line in Path("/etc/os-release").read_text().splitlines():
            if line.startswith("PRETTY_NAME="):
                os_name = line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    compiler = "unknown compiler"
    cxx = shutil.which("c++")
    if cxx:
        compiler = subprocess.run([cxx, "--version"], capture_output=True, text=True,
                                  check=False).stdout.splitlines()[0]
    benchmark = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "libbenchmark-dev"],
                               capture_output=True, text=True, check=False).stdout.strip()
    cores = os.cpu_count() or 1
    details = {"cpu": cpu, "cores": cores, "os": os_name, "kernel": platform.release(),
               "compiler": compiler, "python": platform.python_version(),
               "libbenchmark": benchmark or "unknown",
               "load_average_at_start": list(os.getloadavg()),
               "virtualized": "hypervisor" in Path("/proc/cpuinfo").read_text()
               if Path("/proc/cpuinfo").exists() else None}
    text = f"{cpu}, {cores} cores, {os_name} (Linux {platform.release()}), {compiler}"
    return text, details


# ---- control loop ---------------------------------------------------------------------------

POSTURE = re.compile(r"^(\s+kinematics:\s*)posture\b", re.MULTILINE)


def bench_tree(generated: Path, tmp: Path) -> Path:
    """The tree the control loop is timed on: `generated`, with each robot in posture mode
    (wheels.kinematics: posture) generated twice from its description: under its own name
    with the fixed geometry (what the generic and minimal controllers are compared with, as
    before) and as <robot>_posture with J(q). Both in the same build, so the ratio of their
    cycles is measured in one run."""
    tree = tmp / "generated"
    shutil.copytree(generated, tree)
    for desc in sorted((ROOT / "robots").glob("*/robot.yaml")):
        text = desc.read_text(encoding="utf-8")
        if not POSTURE.search(text):
            continue
        robot = desc.parent.name
        for name, mode in ((robot, "fixed"), (f"{robot}_posture", "posture")):
            work = tmp / "robots" / name
            shutil.copytree(desc.parent, work)  # the URDF paths are relative to it
            variant = re.sub(r"^name:\s*\S+", f"name: {name}", POSTURE.sub(rf"\g<1>{mode}", text),
                             count=1, flags=re.MULTILINE)
            (work / "robot.yaml").write_text(variant, encoding="utf-8")
            cmd = [sys.executable, "-m", "generator", "generate", "-q", "--out", str(tree),
                   str(work)]
            proc = subprocess.run(cmd, capture_output=True, text=True, check=False, cwd=ROOT)
            if proc.returncode != 0:
                raise BenchError(f"`{' '.join(cmd)}` failed:\n{proc.stdout}{proc.stderr}")
    feature_twins(tree, tmp)
    os.environ["MULINEX_BENCH_DESCRIPTIONS"] = str(tmp / "robots")  # for extract_adapter.py
    return tree


# What a feature costs the cycle: a robot that has it, generated again without it into the same
# build (constant-geometry robots only: a posture robot's twin would need its fixed twin too).
# (suffix, the feature, has it?, turn it off) on the parsed robot.yaml.
FEATURE_TWINS: tuple[tuple[str, str, Any, Any], ...] = (
    ("no_pose_odometry", "pose odometry (-> the TwistStamped ~/odom)",
     lambda d: (d.get("publish") or {}).get("odometry") == "pose",
     lambda d: d["publish"].__setitem__("odometry", "twist")),
    ("no_motion_limits", "motion limits",
     lambda d: bool((d.get("wheels") or {}).get("motion_limits")),
     lambda d: d["wheels"].pop("motion_limits")),
)


def feature_twins(tree: Path, tmp: Path) -> None:
    """<robot>_<suffix> beside every robot with the feature (FEATURE_TWINS), generated into
    `tree`: the same description with only that feature off."""
    import yaml

    for desc in sorted((ROOT / "robots").glob("*/robot.yaml")):
        text = desc.read_text(encoding="utf-8")
        if POSTURE.search(text):
            continue
        for suffix, _, has, off in FEATURE_TWINS:
            data = yaml.safe_load(text)
            if not has(data):
                continue
            off(data)
            data["name"] = f"{desc.parent.name}_{suffix}"
            work = tmp / "robots" / data["name"]
            shutil.copytree(desc.parent, work)  # the URDF paths are relative to it
            (work / "robot.yaml").write_text(yaml.safe_dump(data, sort_keys=False),
                                             encoding="utf-8")
            cmd = [sys.executable, "-m", "generator", "generate", "-q", "--out", str(tree),
                   str(work)]
            proc = subprocess.run(cmd, capture_output=True, text=True, check=False, cwd=ROOT)
            if proc.returncode != 0:
                raise BenchError(f"`{' '.join(cmd)}` failed:\n{proc.stdout}{proc.stderr}")


def build_control_loop(generated: Path) -> Path:
    ensure_prerequisites()
    BUILD.mkdir(parents=True, exist_ok=True)
    configure = ["cmake", "-S", str(HERE / "control_loop"), "-B", str(BUILD),
                 "-DCMAKE_BUILD_TYPE=Release", f"-DMULINEX_GENERATED={generated}",
                 f"-DMULINEX_PYTHON={sys.executable}"]
    for cmd in (configure, ["cmake", "--build", str(BUILD), "-j", str(os.cpu_count() or 1)]):
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            raise BenchError(f"`{' '.join(cmd)}` failed:\n{proc.stdout[-4000:]}"
                             f"{proc.stderr[-4000:]}")
    return BUILD / "control_loop_bench"


def pin_prefix() -> list[str]:
    """taskset to the last CPU (the first is where most interrupts land), when there is one."""
    cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    if shutil.which("taskset") and len(cpus) > 1:
        return ["taskset", "-c", str(cpus[-1])]
    return []


def run_control_loop(binary: Path, repetitions: int, min_time: float,
                     check_cycles: int) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.json"
        check = f"--check-cycles={check_cycles}" if check_cycles > 0 else "--skip-check"
        cmd = [*pin_prefix(), str(binary), check,
               f"--benchmark_repetitions={repetitions}", f"--benchmark_min_time={min_time}",
               "--benchmark_enable_random_interleaving=true",
               f"--benchmark_out={out}", "--benchmark_out_format=json"]
        say(f"  {' '.join(cmd)}")
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
        lines = proc.stdout.splitlines()
        for line in lines:
            if line.startswith(("CHECK", "NOTE", "MISMATCH", "FAILED")):
                say(f"  {line}")
        if proc.returncode != 0:
            raise BenchError(f"control_loop_bench exited {proc.returncode}:\n"
                             f"{proc.stdout[-3000:]}{proc.stderr[-3000:]}")
        data = json.loads(out.read_text())
    allocs = {}
    for line in lines:
        m = re.match(r"ALLOC (\S+) ([0-9.]+)", line)
        if m:
            allocs[m.group(1)] = float(m.group(2))
    runs: dict[str, list[dict[str, float]]] = collections.defaultdict(list)
    for b in data["benchmarks"]:
        if b.get("run_type") == "iteration" and not b.get("error_occurred"):
            name = b["run_name"].split("/min_warmup_time")[0]
            runs[name].append({"cpu": b["cpu_time"], "real": b["real_time"],
                               "messages": b.get("messages_per_cycle", 0.0)})
    stats = {}
    for name, reps in runs.items():
        cpu = sorted(r["cpu"] for r in reps)
        real = sorted(r["real"] for r in reps)
        stats[name] = {"cpu_ns": _spread(cpu), "real_ns": _spread(real),
                       "allocs_per_cycle": allocs.get(name),
                       "messages_per_cycle": min(r["messages"] for r in reps)}
    return {"benchmarks": stats, "checks": [x for x in lines if x.startswith(("CHECK", "NOTE"))],
            "context": data.get("context", {})}


PACE_US = 2000  # harness.hpp's kCycle: 500 Hz, the generated controllers.yaml update_rate


def run_paced(binary: Path, repetitions: int, cycles: int, pace_us: int) -> dict[str, Any]:
    """The paced runs (paced.hpp), `repetitions` times: per <robot>/paced/<variant>, the median
    over the runs of each run's median update() (and its p99), messages and allocations per
    cycle. Not under taskset: the binary puts the cycle on the last CPU and every other thread
    on the others itself."""
    runs: dict[str, list[dict[str, float]]] = collections.defaultdict(list)
    cmd = [str(binary), f"--paced={cycles}", f"--pace-us={pace_us}"]
    say(f"  {' '.join(cmd)}  (x{repetitions})")
    for _ in range(repetitions):
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            raise BenchError(f"control_loop_bench --paced exited {proc.returncode}:\n"
                             f"{proc.stdout[-3000:]}{proc.stderr[-3000:]}")
        for line in proc.stdout.splitlines():
            m = re.match(r"PACED (\S+) (.*)", line)
            if m:
                runs[m.group(1)].append({k: float(v) for k, v in
                                         (kv.split("=") for kv in m.group(2).split())})
    out: dict[str, Any] = {}
    for name, reps in runs.items():
        med = sorted(r["median_ns"] for r in reps)
        out[name] = {"median_ns": _spread(med)["median"], "spread_ns": _spread(med),
                     "p99_ns": _spread(sorted(r["p99_ns"] for r in reps))["median"],
                     "messages_per_cycle": min(r["messages_per_cycle"] for r in reps),
                     "allocs_per_cycle": max(r["allocs_per_cycle"] for r in reps),
                     "cycles": int(reps[0]["cycles"]), "pace_ns": int(reps[0]["pace_ns"])}
    return out


def _spread(values: list[float]) -> dict[str, float]:
    n = len(values)
    median = values[n // 2] if n % 2 else (values[n // 2 - 1] + values[n // 2]) / 2
    mean = sum(values) / n
    std = (sum((v - mean) ** 2 for v in values) / (n - 1)) ** 0.5 if n > 1 else 0.0
    return {"median": median, "min": values[0], "max": values[-1], "stddev": std,
            "cv_percent": 100 * std / mean if mean else 0.0, "repetitions": n}


# ---- callgrind: instructions per cycle and per source line ------------------------------------

def callgrind(binary: Path, name: str, cycles: int, out: Path) -> int:
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
           "--toggle-collect=*measured_cycles*", "--compress-strings=no", "--compress-pos=no",
           str(binary), f"--profile={name}", f"--profile-cycles={cycles}"]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    m = re.search(r"Collected : (\d+)", proc.stderr)
    if proc.returncode != 0 or m is None:
        raise BenchError(f"callgrind of {name} failed:\n{proc.stderr[-2000:]}")
    return int(m.group(1))


def line_costs(profile: Path) -> dict[tuple[str, int], int]:
    """Self cost (Ir) per (source file, line) from an uncompressed callgrind output file."""
    costs: dict[tuple[str, int], int] = collections.Counter()
    current, skip = "?", False
    for line in profile.read_text(errors="replace").splitlines():
        if line.startswith(("fl=", "fi=", "fe=")):
            current = line[3:].strip()
        elif line.startswith("calls="):
            skip = True  # the next cost line is the call's inclusive cost
        elif line[:1].isdigit():
            if skip:
                skip = False
                continue
            parts = line.split()
            if len(parts) >= 2:
                costs[(current, int(parts[0]))] += int(parts[1])
    return costs


def _group(file: str) -> str:
    if file.endswith("core.hpp"):
        return "core.hpp (generated core)"
    if "/robots/bench_" in file:
        return "adapter (generated .cpp, pasted)"
    if file.endswith("ros_fakes.hpp") or "rwlock" in file or "shared_mutex" in file:
        return "loaned interfaces (Jazzy handle: shared_mutex try-lock per access)"
    if file.endswith("realtime_buffer.hpp") or any(x in file for x in ("pthread", "gthr", "mutex")):
        return "RealtimeBuffer / mutex (hand-over)"
    if "harness.hpp" in file:
        return "harness (twist delivery, state perturbation)"
    if file.endswith("minimal_omniquad.hpp"):
        return "minimal_omniquad.hpp"
    if "generic_controller" in file:
        return "generic_controller.cpp"
    return "C++ library (std::, libc)"


def _source_line(file: str, line: int) -> str:
    try:
        return Path(file).read_text(errors="replace").splitlines()[line - 1].strip()
    except (OSError, IndexError):
        return ""


def profile_control_loop(binary: Path, names: list[str], cycles: int) -> dict[str, Any]:
    if shutil.which("valgrind") is None:
        return {"skipped": "valgrind not installed (apt-get install valgrind)"}
    result: dict[str, Any] = {"cycles": cycles, "instructions_per_cycle": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            out = Path(tmp) / (name.replace("/", "_") + ".cg")
            total = callgrind(binary, name, cycles, out)
            result["instructions_per_cycle"][name] = total / cycles
            if name.endswith("/generated") or name.endswith("/minimal"):
                costs = line_costs(out)
                groups: dict[str, float] = collections.defaultdict(float)
                for (file, _), ir in costs.items():
                    groups[_group(file)] += ir / cycles
                top = sorted(costs.items(), key=lambda kv: -kv[1])[:25]
                result.setdefault("breakdown", {})[name] = {
                    "by_part": dict(sorted(groups.items(), key=lambda kv: -kv[1])),
                    "top_lines": [{"file": _short(f), "line": ln, "ir_per_cycle": ir / cycles,
                                   "source": _source_line(f, ln)} for (f, ln), ir in top]}
    return result


def _short(file: str) -> str:
    for marker in ("generated/", "benchmarks/", "/robots/"):
        if marker in file:
            return file[file.index(marker):].lstrip("/")
    return file


# ---- generation -----------------------------------------------------------------------------

def run_generation(quick: bool) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "generation.json"
        cmd = [sys.executable, str(HERE / "generation.py"), "--json", str(out)]
        if quick:
            cmd += ["--variants", "1,10,100", "--repeat", "1", "--profile-robots", "5"]
        say(f"  {' '.join(cmd)}")
        proc = subprocess.run(cmd, check=False)
        if proc.returncode != 0:
            raise BenchError(f"generation.py exited {proc.returncode}")
        return json.loads(out.read_text())  # type: ignore[no-any-return]


# ---- report ---------------------------------------------------------------------------------

def control_entries(loop: dict[str, Any], prof: dict[str, Any]) -> dict[str, Any]:
    bench = loop["benchmarks"]
    ipc = prof.get("instructions_per_cycle", {})
    robots = sorted({name.split("/")[0] for name in bench})
    out: dict[str, Any] = {}
    for robot in robots:
        scenarios: dict[str, Any] = {}
        for scenario in ("active", "homing"):  # (a posture twin's "moving": _posture_twin)
            def get(variant: str, sc: str = scenario, r: str = robot) -> dict[str, Any] | None:
                found: dict[str, Any] | None = bench.get(f"{r}/{sc}/{variant}")
                return found
            gen, gnr, mini = get("generated"), get("generic"), get("minimal")
            if gen is None or gnr is None:
                continue
            entry: dict[str, Any] = {
                "generated_ns": gen["cpu_ns"]["median"], "generic_ns": gnr["cpu_ns"]["median"]}
            if mini is not None:
                entry["minimal_ns"] = mini["cpu_ns"]["median"]
            entry["allocations_per_cycle"] = {"generated": gen["allocs_per_cycle"],
                                              "generic": gnr["allocs_per_cycle"]}
            if mini is not None:
                entry["allocations_per_cycle"]["minimal"] = mini["allocs_per_cycle"]
            entry["ratios"] = {
                "generated_over_generic": entry["generated_ns"] / entry["generic_ns"],
                "generic_over_generated": entry["generic_ns"] / entry["generated_ns"]}
            if mini is not None:
                entry["ratios"]["generated_over_minimal"] = (entry["generated_ns"]
                                                             / entry["minimal_ns"])
            entry["spread_ns"] = {v: x["cpu_ns"] for v, x in
                                  (("generated", gen), ("generic", gnr), ("minimal", mini))
                                  if x is not None}
            entry["wall_clock_median_ns"] = {v: x["real_ns"]["median"] for v, x in
                                             (("generated", gen), ("generic", gnr),
                                              ("minimal", mini)) if x is not None}
            instr = {v: ipc[f"{robot}/{scenario}/{v}"] for v in ("generated", "generic", "minimal")
                     if f"{robot}/{scenario}/{v}" in ipc}
            if instr:
                entry["instructions_per_cycle"] = instr
                if "minimal" in instr:
                    entry["ratios"]["generated_over_minimal_instructions"] = (
                        instr["generated"] / instr["minimal"])
            scenarios[scenario] = entry
        if "active" in scenarios:
            out[robot] = {**scenarios["active"], "scenario": "active",
                          "scenarios": scenarios}
    for robot, entry in out.items():
        _posture_twin(robot, entry, bench, ipc)
    return out


def feature_costs(loop: dict[str, Any]) -> dict[str, Any]:
    """Per robot and feature twin: the generated cycle with the feature and without it."""
    found: dict[str, Any] = {}
    for suffix, feature, _, _ in FEATURE_TWINS:
        for robot, entry in loop.items():
            twin = loop.get(f"{robot}_{suffix}")
            if twin is None:
                continue
            ins, twin_ins = (e.get("instructions_per_cycle", {}).get("generated")
                             for e in (entry, twin))
            found.setdefault(robot, {})[suffix] = {
                "feature": feature, "with_ns": entry["generated_ns"],
                "without_ns": twin["generated_ns"],
                "with_over_without": entry["generated_ns"] / twin["generated_ns"],
                "instructions_with": ins, "instructions_without": twin_ins}
    return found


def publishing_entries(loop: dict[str, Any], paced: dict[str, Any],
                       prof: dict[str, Any]) -> dict[str, Any]:
    """Per robot: update() as the controller_manager times it (paced, wall clock, median) bare,
    with one RealtimePublisher per topic (today's) and with the one hand-over (the adapter's),
    the messages each publishes per cycle; and the back-to-back CPU times of the same three."""
    bench = loop["benchmarks"]
    ipc = prof.get("instructions_per_cycle", {})
    out: dict[str, Any] = {}
    for robot in sorted({name.split("/")[0] for name in paced}):
        got = {v: paced.get(f"{robot}/paced/{v}") for v in ("generated", "per_topic", "handover")}
        if any(x is None for x in got.values()):
            continue
        bare, per, hand = (got[v] for v in ("generated", "per_topic", "handover"))
        assert bare is not None and per is not None and hand is not None
        entry: dict[str, Any] = {
            "bare_ns": bare["median_ns"], "per_topic_ns": per["median_ns"],
            "handover_ns": hand["median_ns"],
            "handover_over_per_topic": hand["median_ns"] / per["median_ns"],
            "publishing_ns": {"per_topic": per["median_ns"] - bare["median_ns"],
                              "handover": hand["median_ns"] - bare["median_ns"]},
            "p99_ns": {"bare": bare["p99_ns"], "per_topic": per["p99_ns"],
                       "handover": hand["p99_ns"]},
            "messages_per_cycle": {"per_topic": per["messages_per_cycle"],
                                   "handover": hand["messages_per_cycle"]},
            "spread_ns": {"bare": bare["spread_ns"], "per_topic": per["spread_ns"],
                          "handover": hand["spread_ns"]},
            "allocations_per_cycle": {"bare": bare["allocs_per_cycle"],
                                      "per_topic": per["allocs_per_cycle"],
                                      "handover": hand["allocs_per_cycle"]},
            "cycles": bare["cycles"], "pace_ns": bare["pace_ns"]}
        b2b = {v: bench.get(f"{robot}/active/{v}") for v in ("generated", "per_topic", "handover")}
        if all(x is not None for x in b2b.values()):
            pairs = [(k, x) for k, x in zip(("bare", "per_topic", "handover"), b2b.values(),
                                            strict=True) if x is not None]
            entry["back_to_back_cpu_ns"] = {k: x["cpu_ns"]["median"] for k, x in pairs}
            entry["back_to_back_messages_per_cycle"] = {
                k: x["messages_per_cycle"] for k, x in pairs if k != "bare"}
        ins = {k: ipc.get(f"{robot}/active/{v}") for k, v in (("bare", "generated"),
                                                               ("handover", "handover"))}
        if ins["bare"] and ins["handover"]:
            # Under callgrind the cycles are slow enough for the thread to take every snapshot:
            # the hand-over's whole cost on update()'s side, every cycle copying its snapshot.
            entry["instructions_per_cycle"] = ins
            entry["handover_instructions"] = ins["handover"] - ins["bare"]
        out[robot] = entry
    return out


def _posture_twin(robot: str, entry: dict[str, Any], bench: dict[str, Any],
                  ipc: dict[str, Any]) -> None:
    """The <robot>_posture twin's cycle beside the fixed one (wheels.kinematics: posture)."""
    twin = bench.get(f"{robot}_posture/active/generated")
    if twin is None:
        return
    entry["generated_posture_ns"] = twin["cpu_ns"]["median"]
    entry["allocations_per_cycle"]["generated_posture"] = twin["allocs_per_cycle"]
    entry["ratios"]["posture_over_fixed"] = entry["generated_posture_ns"] / entry["generated_ns"]
    entry["spread_ns"]["generated_posture"] = twin["cpu_ns"]
    entry["wall_clock_median_ns"]["generated_posture"] = twin["real_ns"]["median"]
    moving = bench.get(f"{robot}_posture/moving/generated")
    if moving is not None:  # a leg moving every cycle: J(q) re-evaluated in every cycle
        entry["generated_posture_moving_ns"] = moving["cpu_ns"]["median"]
        entry["allocations_per_cycle"]["generated_posture_moving"] = moving["allocs_per_cycle"]
        entry["ratios"]["posture_moving_over_fixed"] = (entry["generated_posture_moving_ns"]
                                                        / entry["generated_ns"])
        entry["spread_ns"]["generated_posture_moving"] = moving["cpu_ns"]
    for key, scenario in (("generated_posture", "active"), ("generated_posture_moving", "moving")):
        name = f"{robot}_posture/{scenario}/generated"
        if name in ipc and "instructions_per_cycle" in entry:
            entry["instructions_per_cycle"][key] = ipc[name]


def generation_entry(gen: dict[str, Any]) -> dict[str, Any]:
    fleet = gen["fleet"]
    return {
        "fleet_generate_s": fleet["generate_cold_s"]["median"],
        "fleet_check_s": fleet["check_s"]["median"],
        "variants_s": {n: v["total_s"] for n, v in gen["variants"].items()},
        "variants_parallel_s": {n: v["parallel_s"] for n, v in gen["variants"].items()},
        "peak_rss_mb": max(gen["peak_rss_mb"], gen.get("peak_rss_children_mb", 0.0)),
        "fleet_generate_warm_s": fleet["generate_warm_s"]["median"],
        "fleet_robots": fleet["robots"],
        "fleet_spread_s": {"generate_cold": fleet["generate_cold_s"],
                           "generate_warm": fleet["generate_warm_s"], "check": fleet["check_s"],
                           "import_generator_cli": fleet["import_generator_cli_s"]},
        "fleet_cpu_s": fleet.get("cpu_s", {}),
        "variants_per_robot_ms": {n: v["per_robot_s"] * 1000 for n, v in gen["variants"].items()},
        "variants_breakdown_s": {n: {k: v[k] for k in ("describe_s", "outputs_s", "write_s")}
                                 for n, v in gen["variants"].items()},
        "peak_rss_in_process_mb": gen["peak_rss_mb"],
        "peak_rss_largest_child_mb": gen.get("peak_rss_children_mb"),
        "imports_s": gen.get("imports_s", {}),
        "first_robot": gen.get("first_robot", {}),
        "probes": gen.get("probes", {}),
        "profile_stages": gen.get("profile", {}).get("stages", []),
        "targets": gen.get("targets", {}),
    }


def _print_targets(t: dict[str, Any]) -> None:
    """The issue-25 ratios, each measured within this run."""
    if not t:
        return
    n = t["variants"]
    over = t.get("per_variant_over_xacro")
    say(f"  per variant ({n}, one process): {t['per_variant_ms']:.0f} ms = "
        f"{over or float('nan'):.2f}x one xacro expansion  target <= 1.5: "
        f"{verdict(over is not None and over <= 1.5)}")
    in_run = t.get("per_variant_over_xacro_in_run")
    if in_run is not None:
        say(f"    ... = {in_run:.2f}x the run's own expansions ({t['xacro_in_run_ms']:.0f} ms "
            f"each)  target <= 1.5: {verdict(in_run <= 1.5)}")
    say(f"  generate -j 2 vs -j 1 ({n} variants): {t['j2_speedup']:.2f}x faster  target >= 1.5: "
        f"{verdict(t['j2_speedup'] >= 1.5)}")
    say(f"  peak RSS 10 vs {n} variants: {t['peak_rss_10_mb']:.0f} / "
        f"{t[f'peak_rss_{n}_mb']:.0f} MB = {t['peak_rss_ratio']:.2f}  target <= 1.10: "
        f"{verdict(t['peak_rss_ratio'] <= 1.10)}")
    say(f"  no-change fleet check vs CLI start-up: {t['fleet_check_s']:.2f} / "
        f"{t['cli_startup_s']:.2f} s = {t['check_over_startup']:.2f}  target <= 1.2: "
        f"{verdict(t['check_over_startup'] <= 1.2)}; "
        f"+{t['check_growth_ms_per_robot']:.1f} ms per unchanged robot")
    say(f"  syncs per robot written: {t['syncs_per_robot_write']:.0f}")


def verdict(ok: bool) -> str:
    return "ok  " if ok else "MISS"


def print_table(results: dict[str, Any]) -> None:
    say("")
    say(f"machine: {results['machine']}")
    loop = results.get("control_loop")
    if loop:
        say("")
        say("control loop, ns per cycle (CPU time, median of repetitions [min-max]); "
            "allocations per cycle; instructions per cycle (callgrind)")
        head = (f"{'robot/scenario':<20} {'generated':>22} {'generic':>24} {'minimal':>22} "
                f"{'generic/gen':>11} {'gen/min':>8} {'allocs g/G/m':>14} {'instr g/G/m':>20}")
        say(head)
        say("-" * len(head))
        for robot, entry in loop.items():
            for scenario, e in entry["scenarios"].items():
                sp = e["spread_ns"]

                def cell(v: str, sp: dict[str, Any] = sp) -> str:
                    if v not in sp:
                        return "-"
                    s = sp[v]
                    return f"{s['median']:.1f} [{s['min']:.0f}-{s['max']:.0f}]"
                a = e["allocations_per_cycle"]
                ins = e.get("instructions_per_cycle", {})
                ratio_min = e["ratios"].get("generated_over_minimal")
                say(f"{robot + '/' + scenario:<20} {cell('generated'):>22} {cell('generic'):>24} "
                    f"{cell('minimal'):>22} {e['ratios']['generic_over_generated']:>10.0f}x "
                    f"{(f'{ratio_min:.2f}' if ratio_min else '-'):>8} "
                    + "/".join(f"{a[v]:.0f}" if a.get(v) is not None else "-"
                               for v in ("generated", "generic", "minimal")).rjust(14) + " "
                    + "/".join(f"{ins[v]:.0f}" if v in ins else "-"
                               for v in ("generated", "generic", "minimal")).rjust(20))
        for robot, entry in loop.items():
            if "generated_posture_ns" in entry:
                r = entry["ratios"]["posture_over_fixed"]
                allocs = entry["allocations_per_cycle"]["generated_posture"]
                ins = entry.get("instructions_per_cycle", {})
                say(f"{robot + '/active posture':<20} {entry['generated_posture_ns']:>10.1f} ns "
                    f"vs fixed {entry['generated_ns']:.1f} ns: {r:.2f}x (target <= 2x: "
                    f"{verdict(r <= 2.0)}), allocations {allocs:.0f}"
                    + (f", instructions {ins['generated_posture']:.0f} vs "
                       f"{ins['generated']:.0f}" if "generated_posture" in ins else ""))
                if "generated_posture_moving_ns" in entry:
                    rm = entry["ratios"]["posture_moving_over_fixed"]
                    am = entry["allocations_per_cycle"]["generated_posture_moving"]
                    say(f"{robot + '/moving posture':<20} "
                        f"{entry['generated_posture_moving_ns']:>10.1f} ns (a leg moving every "
                        f"cycle: J(q) evaluated every cycle): {rm:.2f}x the fixed cycle, "
                        f"allocations {am:.0f}"
                        + (f", instructions {ins['generated_posture_moving']:.0f}"
                           if "generated_posture_moving" in ins else ""))
        head_robot = loop.get("omniquad")
        if head_robot:
            r = head_robot["ratios"]
            say("")
            # generic / generated >= 50x was set when the handles were bare pointers; with
            # Jazzy's handle model both pay the same ~85 instructions per access, so the ratio
            # is reported, not judged (docs/performance.md).
            say(f"targets (omniquad, active): generic/generated {r['generic_over_generated']:.1f}x"
                " (both with the handle model; no target); generated/minimal "
                f"{r.get('generated_over_minimal', float('nan')):.2f} <= 1.25: "
                f"{verdict(r.get('generated_over_minimal', 9) <= 1.25)}; allocations "
                f"{head_robot['allocations_per_cycle']['generated']:.0f} == 0: "
                f"{verdict(head_robot['allocations_per_cycle']['generated'] == 0)}")
    costs = results.get("control_loop_feature_costs")
    if costs:
        say("")
        say("what a feature costs the cycle (active, generated, CPU ns median; instructions):")
        for robot, twins in costs.items():
            for c in twins.values():
                say(f"  {robot:<12} {c['feature']:<44} with {c['with_ns']:>8.1f} ns, without "
                    f"{c['without_ns']:>8.1f} ns: {c['with_over_without']:.2f}x"
                    + (f"; instructions {c['instructions_with']:.0f} vs "
                       f"{c['instructions_without']:.0f}"
                       if c["instructions_with"] and c["instructions_without"] else ""))
    publishing = results.get("control_loop_publishing")
    if publishing:
        say("")
        say("publishing the state topics around the cycle (update() paced at the controller's "
            "rate, wall clock ns, median): bare / one RealtimePublisher per topic / one "
            "hand-over; messages per cycle")
        for robot, e in publishing.items():
            r = e["handover_over_per_topic"]
            a = e["allocations_per_cycle"]
            m = e["messages_per_cycle"]
            say(f"  {robot:<18} {e['bare_ns']:8.1f} {e['per_topic_ns']:9.1f} "
                f"{e['handover_ns']:9.1f}   hand-over / per-topic {r:.2f} (target <= 0.5: "
                f"{verdict(r <= 0.5)}), messages {m['per_topic']:.3f} / {m['handover']:.3f}, "
                "allocations " + "/".join(f"{a[v]:.0f}" for v in ("bare", "per_topic",
                                                                  "handover")))
    gen = results.get("generation")
    if gen:
        say("")
        say("generation (wall-clock seconds)")
        say(f"  fleet generate ({gen['fleet_robots']} robots, fresh process, cold): "
            f"{gen['fleet_generate_s']:.2f} s  (warm {gen['fleet_generate_warm_s']:.2f} s)"
            f"  target <= 2 s: {verdict(gen['fleet_generate_s'] <= 2.0)}")
        say(f"  fleet check (fresh process): {gen['fleet_check_s']:.2f} s  target <= 1.5 s: "
            f"{verdict(gen['fleet_check_s'] <= 1.5)}")
        for n, s in gen["variants_s"].items():
            per = gen["variants_per_robot_ms"][n]
            note = ""
            if n == "1000":
                note = f"  target <= 30 s: {verdict(s <= 30)}"
            par = gen["variants_parallel_s"][n]
            say(f"  {n:>5} variants in one process: {s:8.2f} s  ({per:6.1f} ms/robot){note}; "
                f"generate -j 0: {par:.2f} s")
        say(f"  peak RSS: {gen['peak_rss_mb']:.0f} MB")
        _print_targets(gen.get("targets", {}))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=("control", "generation"))
    parser.add_argument("--quick", action="store_true",
                        help="3 repetitions, shorter checks, variants up to 100")
    parser.add_argument("--repetitions", type=int, default=10)
    parser.add_argument("--min-time", type=float, default=0.5,
                        help="seconds per repetition (Google Benchmark --benchmark_min_time)")
    parser.add_argument("--check-cycles", type=int, default=200000)
    parser.add_argument("--skip-check", action="store_true",
                        help="time without the equivalence checks (recorded in results.json)")
    parser.add_argument("--generated", type=Path, default=ROOT / "generated")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    if args.quick:
        args.repetitions, args.min_time, args.check_cycles = 3, 0.1, 20000
    if args.skip_check:
        args.check_cycles = 0

    text, details = machine()
    results: dict[str, Any] = {"machine": text}
    if args.out.exists():  # keep the other half when only one is run
        try:
            old = json.loads(args.out.read_text())
            results.update({k: v for k, v in old.items() if k != "machine"})
        except ValueError:
            pass
    try:
        if args.only in (None, "control"):
            say("control loop: build")
            tmp_tree = tempfile.TemporaryDirectory()
            binary = build_control_loop(bench_tree(args.generated.resolve(), Path(tmp_tree.name)))
            say("control loop: equivalence checks, allocations, timing")
            loop = run_control_loop(binary, args.repetitions, args.min_time, args.check_cycles)
            say("control loop: callgrind (instructions per cycle)")
            prof = profile_control_loop(binary, sorted(
                n for n in loop["benchmarks"] if n.endswith(("/generated", "/generic",
                                                             "/minimal", "/handover"))),
                                        5000 if args.quick else 20000)
            results["control_loop"] = control_entries(loop, prof)
            results["control_loop_feature_costs"] = feature_costs(results["control_loop"])
            say("control loop: paced (update() at the controller's rate, as the "
                "controller_manager times it)")
            paced = run_paced(binary, 1 if args.quick else 3, 1000 if args.quick else 2000,
                              PACE_US)
            results["control_loop_publishing"] = publishing_entries(loop, paced, prof)
            results["control_loop_checks"] = loop["checks"]
            results["control_loop_profile"] = prof
            results["control_loop_method"] = {
                "time": "CPU time per cycle (Google Benchmark cpu_time), median over "
                        f"{args.repetitions} repetitions of >= {args.min_time} s each, random "
                        "interleaving, 0.2 s warm-up, pinned with taskset when available",
                "scenario": "active: ACTIVE with a new twist through the controller's own "
                            "hand-over every cycle; homing: HOMING (re-armed when it ends)",
                "build": "CMake Release (-O3 -DNDEBUG) + -g, no -march",
                "paced": "control_loop_publishing: update() once every "
                         f"{PACE_US} us (sleep_until), timed alone with the steady clock, the "
                         "cycle's thread on the last CPU and every other thread on the others; "
                         "median of each run's median over "
                         f"{1 if args.quick else 3} runs of {1000 if args.quick else 2000} "
                         "cycles",
                "equivalence_checks": "skipped (--skip-check)" if args.check_cycles <= 0 else
                f"{args.check_cycles} cycles per robot",
                "context": loop["context"]}
        if args.only in (None, "generation"):
            say("generation")
            results["generation"] = generation_entry(run_generation(args.quick))
    except BenchError as exc:
        print(f"benchmarks/run.py: {exc}", file=sys.stderr)
        return 1
    details["load_average_at_end"] = list(os.getloadavg())
    results["machine_details"] = details
    args.out.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    print_table(results)
    say(f"\nwrote {args.out.relative_to(ROOT) if args.out.is_relative_to(ROOT) else args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
