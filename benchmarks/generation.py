#!/usr/bin/env python3
"""Generation benchmark: how long mulinex-gen takes, and where the time goes.

Measures (wall-clock seconds):

* ``fleet generate``: ``mulinex-gen generate --out TMP`` over robots/*/robot.yaml as a fresh
  process, cold (empty output dir) and warm (second run, every file unchanged);
* ``fleet check``: ``mulinex-gen check --out TMP`` (up to date) as a fresh process;
* N synthetic variants (N = 1, 10, 100, 1000) generated in one process through
  generator.pipeline.describe + generator.render.assemble.outputs +
  generator.render.output.write: omnicar clones with their own name and geometry (copied
  xacro with the wheel positions scaled, the scaled driveshaft declared in robot.yaml), a
  distinct set per N, so no cache sees the same URDF twice;
* peak RSS (resource.getrusage) of this process and of the largest child process;
* where the time goes: imports of a fresh process (python -X importtime), a cProfile of the
  variants run (cumulative time of the pipeline stages, per robot), and pyinstrument's call tree
  when pyinstrument is installed.

Usage: python benchmarks/generation.py [--variants 1,10,100,1000] [--repeat 3] [--json FILE]
Run from anywhere; the repository root is found from this file's location.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import os
import pstats
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# Pipeline stages to report from the profile: (label, module path suffix, function name).
STAGES = [
    ("describe (load + schema + URDF + checks + kinematics)", "generator/pipeline.py", "describe"),
    ("  YAML load", "generator/source/load.py", "load_yaml"),
    ("  JSON Schema validation", "generator/source/schema.py", "validate"),
    ("  xacro expansion", "generator/source/load.py", "expand_urdf"),
    ("  URDF parse (Pinocchio + XML)", "generator/source/urdf.py", "parse_urdf"),
    ("  semantic checks", "generator/validate/checks.py", "check"),
    ("  kinematics (Pinocchio geometry + CasADi)", "generator/kinematics/derive.py", "derive"),
    ("outputs (render everything in memory)", "generator/render/assemble.py", "outputs"),
    ("  controller view model", "generator/render/view.py", "controller_view"),
    ("  Jinja rendering", "generator/render/environment.py", "render"),
    ("  clang-format (cache, else subprocess)", "generator/render/formatter.py", "format_cpp"),
    ("  wheel layout SVG (matplotlib)", "generator/render/plot.py", "wheel_layout_svg"),
    ("write (atomic writes + manifest)", "generator/render/output.py", "write"),
    ("  fsync", "~", "<built-in method posix.fsync>"),
    ("  subprocess.run", "subprocess.py", "run"),
]
IMPORTS = ["matplotlib", "matplotlib.pyplot", "pinocchio", "casadi", "numpy", "jinja2", "xacro",
           "jsonschema", "yaml", "generator"]


def cli() -> list[str]:
    script = Path(sys.executable).with_name("mulinex-gen")
    return [str(script)] if script.exists() else [sys.executable, "-m", "generator"]


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


CPU: dict[str, list[float]] = {}  # label -> CPU seconds of each fresh process (incl. its children)


def timed_process(args: list[str], cwd: Path, extra: list[str] | None = None,
                  label: str = "") -> tuple[float, str]:
    cpu0 = _children_cpu()
    start = time.perf_counter()
    proc = subprocess.run([*(extra or cli()), *args], cwd=cwd, capture_output=True, text=True,
                          check=False)
    elapsed = time.perf_counter() - start
    if label:
        CPU.setdefault(label, []).append(_children_cpu() - cpu0)
    if proc.returncode != 0:
        sys.exit(f"generation.py: `{' '.join(args)}` exited {proc.returncode}:\n"
                 f"{proc.stdout}{proc.stderr}")
    return elapsed, proc.stderr


def summary(values: list[float]) -> dict[str, Any]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values),
            "runs": values}


def fleet(repeat: int, work: Path) -> dict[str, Any]:
    cold, warm, check = [], [], []
    for i in range(repeat):
        out = work / f"fleet{i}"
        cold.append(timed_process(["generate", "--out", str(out)], ROOT, label="cold")[0])
        warm.append(timed_process(["generate", "--out", str(out)], ROOT, label="warm")[0])
        check.append(timed_process(["check", "--out", str(out)], ROOT, label="check")[0])
    startup = [timed_process([], ROOT, [sys.executable, "-c", "import generator.cli.main"],
                             label="import")[0] for _ in range(repeat)]
    robots = len(sorted((ROOT / "robots").glob("*/robot.yaml")))
    return {"robots": robots, "generate_cold_s": summary(cold), "generate_warm_s": summary(warm),
            "check_s": summary(check), "import_generator_cli_s": summary(startup),
            "cpu_s": {k: summary(v) for k, v in CPU.items()}}


def import_times(work: Path) -> dict[str, float]:
    """Cumulative import time [s] of the heavy packages in a fresh `check` process."""
    out = work / "fleet0"
    _, stderr = timed_process(["check", "--out", str(out)], ROOT,
                              [sys.executable, "-X", "importtime", "-m", "generator"])
    found: dict[str, float] = {}
    for line in stderr.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+(\d+) \|\s+(\S.*)$", line)
        if m and m.group(2).strip() in IMPORTS:
            found[m.group(2).strip()] = int(m.group(1)) / 1e6
    return found


# ---- synthetic variants ---------------------------------------------------------------------

def make_variants(base: Path, n: int, offset: int) -> list[Path]:
    """n omnicar clones below `base`, each with a unique name and wheel geometry."""
    src = ROOT / "robots" / "omnicar"
    yaml_text = (src / "robot.yaml").read_text(encoding="utf-8")
    xacro_text = (src / "urdf" / "omnicar.urdf.xacro").read_text(encoding="utf-8")
    x0 = float(re.search(r'name="wheel_x" value="([0-9.]+)"', xacro_text).group(1))  # type: ignore[union-attr]
    y0 = float(re.search(r'name="wheel_y" value="([0-9.]+)"', xacro_text).group(1))  # type: ignore[union-attr]
    paths = []
    for i in range(n):
        k = offset + i
        scale = 0.8 + (k % 1999) * 0.0002  # distinct geometry for every variant
        x, y = round(x0 * scale, 6), round(y0 * scale, 6)
        name = f"omnicar_v{k:05d}"
        d = base / name
        (d / "urdf").mkdir(parents=True)
        (d / "urdf" / "omnicar.urdf.xacro").write_text(
            re.sub(r'name="wheel_y" value="[0-9.]+"', f'name="wheel_y" value="{y}"',
                   re.sub(r'name="wheel_x" value="[0-9.]+"', f'name="wheel_x" value="{x}"',
                          xacro_text)), encoding="utf-8")
        text = re.sub(r"^name: .*$", f"name: {name}", yaml_text, flags=re.M)
        text = re.sub(r"driveshaft: \{[^}]*\}", f"driveshaft: {{x: {x}, y: {y}}}", text)
        text = text.replace("../../schemas/", str(ROOT / "schemas") + "/")
        (d / "robot.yaml").write_text(text, encoding="utf-8")
        paths.append(d)
    return paths


def generate_in_process(paths: list[Path], out: Path) -> dict[str, float]:
    from generator import pipeline
    from generator.render import assemble, output

    t0 = time.perf_counter()
    described = [pipeline.describe(p) for p in paths]
    t1 = time.perf_counter()
    bad = [d for d in described if not d.ok]
    if bad:
        lines = [x.format() for x in bad[0].diagnostics]
        sys.exit(f"generation.py: variant {bad[0].source} is invalid:\n" + "\n".join(lines))
    valid = [(d.robot, d.kinematics) for d in described]
    sets = assemble.outputs(valid)  # type: ignore[arg-type]
    t2 = time.perf_counter()
    output.write(out, sets)
    t3 = time.perf_counter()
    return {"describe_s": t1 - t0, "outputs_s": t2 - t1, "write_s": t3 - t2, "total_s": t3 - t0}


def generate_parallel(paths: list[Path], out: Path) -> float:
    """`mulinex-gen generate -j 0` (one worker process per CPU) on `paths`, in this process."""
    from generator.cli.main import main as cli_main

    t0 = time.perf_counter()
    code = cli_main(["generate", "--quiet", "--jobs", "0", "--out", str(out),
                     *(str(p) for p in paths)])
    if code != 0:
        sys.exit(f"generation.py: parallel generate exited {code}")
    return time.perf_counter() - t0


def peak_rss_mb(who: int) -> float:
    return resource.getrusage(who).ru_maxrss / 1024.0  # KiB on Linux


def variants(counts: list[int], work: Path) -> dict[str, Any]:
    import generator.pipeline  # noqa: F401  (imports are not part of the per-robot cost)

    results: dict[str, Any] = {}
    offset = 0
    for n in counts:
        base = work / f"variants{n}"
        paths = make_variants(base, n, offset)
        offset += n
        times = generate_in_process(paths, work / f"out{n}")
        times["per_robot_s"] = times["total_s"] / n
        times["peak_rss_mb"] = peak_rss_mb(resource.RUSAGE_SELF)
        # the same robots again with the CLI's process pool (new names: nothing is cached)
        parallel_paths = make_variants(work / f"parallel{n}", n, offset + 500000)
        times["parallel_s"] = generate_parallel(parallel_paths, work / f"parallel_out{n}")
        shutil.rmtree(work / f"parallel{n}", ignore_errors=True)
        results[str(n)] = times
        print(f"  {n:5d} variants: {times['total_s']:8.2f} s  ({times['per_robot_s'] * 1000:7.1f} "
              f"ms/robot; describe {times['describe_s']:.2f}, outputs {times['outputs_s']:.2f}, "
              f"write {times['write_s']:.2f}; peak RSS {times['peak_rss_mb']:.0f} MB); "
              f"generate -j 0: {times['parallel_s']:.2f} s ({os.cpu_count()} CPUs)",
              flush=True)
        shutil.rmtree(base, ignore_errors=True)
    return results


# ---- issue 25 targets: ratios measured in this run ------------------------------------------

# The CLI's main in a fresh process, its xacro expansions timed where the pipeline calls
# them (in this process only: with -j 2 they run in the workers).
_CLI_RSS = ("import resource, sys, time\n"
            "from generator import pipeline\n"
            "from generator.cli.main import main\n"
            "spent, calls, expand = [0.0], [0], pipeline.expand\n"
            "def timed(*args):\n"
            "    t = time.perf_counter()\n"
            "    try:\n"
            "        return expand(*args)\n"
            "    finally:\n"
            "        spent[0] += time.perf_counter() - t; calls[0] += 1\n"
            "pipeline.expand = timed\n"
            "t = time.perf_counter(); code = main(sys.argv[1:]); t = time.perf_counter() - t\n"
            "print(code, t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,\n"
            "      spent[0], calls[0])\n")


@dataclass(frozen=True)
class CliRun:
    seconds: float  # inside main
    rss_mb: float  # peak
    xacro_s: float  # inside the pipeline's xacro expansions (this process's)
    expansions: int


def _cli_run(args: list[str]) -> CliRun:
    """The CLI in a fresh process."""
    proc = subprocess.run([sys.executable, "-c", _CLI_RSS, *args], cwd=ROOT, check=True,
                          capture_output=True, text=True)
    code, seconds, rss, xacro_s, expansions = proc.stdout.splitlines()[-1].split()
    if code != "0":
        sys.exit(f"generation.py: mulinex-gen {' '.join(args[:2])} exited {code}")
    return CliRun(float(seconds), float(rss), float(xacro_s), int(expansions))


_XACRO_ONLY = ("import sys, time\n"
               "from pathlib import Path\n"
               "from generator.source.load import expand_urdf\n"
               "expand_urdf(Path(sys.argv[1]), {}, {})  # xacro's own imports and caches\n"
               "t = time.perf_counter()\n"
               "for f in sys.argv[1:]: expand_urdf(Path(f), {}, {})\n"
               "print((time.perf_counter() - t) / len(sys.argv[1:]) * 1000)\n")


def _xacro_ms(variants: list[Path]) -> float:
    """One xacro expansion [ms] of the variants' own xacro files, in a fresh process: the
    floor of a variant whose geometry differs, timed beside the generate runs it divides."""
    files = [str(v / "urdf" / "omnicar.urdf.xacro") for v in variants]
    proc = subprocess.run([sys.executable, "-c", _XACRO_ONLY, *files], cwd=ROOT, check=True,
                          capture_output=True, text=True)
    return float(proc.stdout.splitlines()[-1])


def _syncs_per_robot(work: Path) -> float:
    """os.fsync + os.sync calls of one robot's first write (with its message package)."""
    from generator import pipeline
    from generator.render import assemble, output

    d = pipeline.describe(make_variants(work / "sync_variant", 1, 60000)[0])
    sets = assemble.outputs([(d.robot, d.kinematics)])  # type: ignore[list-item]
    count = [0]
    real_fsync, real_sync = os.fsync, os.sync

    def fsync(fd: Any) -> None:
        count[0] += 1
        real_fsync(fd)

    def sync() -> None:
        count[0] += 1
        real_sync()

    os.fsync, os.sync = fsync, sync
    try:
        output.write(work / "sync_out", sets)
    finally:
        os.fsync, os.sync = real_fsync, real_sync
    return count[0] / 1.0


CHECK_PAIRS = 15  # no-change check / start-up pairs of the targets run


def targets(work: Path, n: int, repeat: int, probe_xacro_ms: float | None) -> dict[str, Any]:
    """The issue-25 ratios: per variant vs one xacro expansion (of the same variants, timed
    just before and after the run), `-j 2` vs `-j 1`, peak RSS of 10 vs n variants, a
    no-change `check` vs the CLI's start-up, its growth per robot."""
    small = make_variants(work / "t_small", 10, 200000)
    big = make_variants(work / "t_big", n, 210000)
    big_j = make_variants(work / "t_big_j", n, 220000)  # new names and geometry: no cache
    run_small = _cli_run(["generate", "-q", "--out", str(work / "t_small_out"),
                          *map(str, small)])
    sample = big[::max(1, n // 50)]  # xacro timed before and after, on the same load
    xacro_before = _xacro_ms(sample)
    run_big = _cli_run(["generate", "-q", "--out", str(work / "t_big_out"), *map(str, big)])
    xacro_ms = (xacro_before + _xacro_ms(sample)) / 2
    t_big, rss_small, rss_big = run_big.seconds, run_small.rss_mb, run_big.rss_mb
    t_big_j = _cli_run(["generate", "-q", "-j", "2", "--out", str(work / "t_big_j_out"),
                        *map(str, big_j)]).seconds
    check_small = [_cli_run(["check", "--out", str(work / "t_small_out"),
                             *map(str, small)]).seconds for _ in range(repeat)]
    check_big = [_cli_run(["check", "--out", str(work / "t_big_out"),
                           *map(str, big)]).seconds for _ in range(repeat)]
    fleet_out = work / "t_fleet"
    timed_process(["generate", "--out", str(fleet_out)], ROOT)
    # A check and a start-up back to back, CHECK_PAIRS times: a shift of the machine's load
    # (other jobs on shared cores move a fresh process by +-50 ms) then hits both of a pair.
    pairs = [(timed_process(["check", "--out", str(fleet_out)], ROOT)[0],
              timed_process(["--version"], ROOT)[0]) for _ in range(max(repeat, CHECK_PAIRS))]
    check, startup = [c for c, _ in pairs], [s for _, s in pairs]
    per_ms = t_big / n * 1000
    found: dict[str, Any] = {
        "variants": n, "per_variant_ms": per_ms, "per_variant_10_ms": run_small.seconds / 10 * 1000,
        "xacro_expand_ms": xacro_ms, "xacro_expand_probe_ms": probe_xacro_ms,
        "per_variant_over_xacro": per_ms / xacro_ms,
        # the same expansions timed inside the run they are part of: the same load on both
        "xacro_in_run_ms": run_big.xacro_s / run_big.expansions * 1000,
        "per_variant_over_xacro_in_run": t_big / run_big.xacro_s * run_big.expansions / n,
        "generate_j1_s": t_big, "generate_j2_s": t_big_j, "j2_speedup": t_big / t_big_j,
        "peak_rss_10_mb": rss_small, f"peak_rss_{n}_mb": rss_big,
        "peak_rss_ratio": rss_big / rss_small,
        "fleet_check_s": statistics.median(check), "cli_startup_s": statistics.median(startup),
        "check_over_startup": statistics.median(c / s for c, s in pairs),
        "check_startup_pairs": len(pairs),
        "check_growth_ms_per_robot": (statistics.median(check_big) - statistics.median(
            check_small)) / (n - 10) * 1000,
        "syncs_per_robot_write": _syncs_per_robot(work),
    }
    for name in ("t_small", "t_big", "t_big_j", "t_small_out", "t_big_out", "t_big_j_out"):
        shutil.rmtree(work / name, ignore_errors=True)
    return found


# ---- profiles -------------------------------------------------------------------------------

def _match(func: tuple[str, int, str], suffix: str, name: str) -> bool:
    file, _, fn = func
    return fn == name and (file.endswith(suffix) or (suffix == "~" and file == "~"))


def stage_costs(stats: pstats.Stats, robots: int) -> list[dict[str, Any]]:
    raw: dict[Any, Any] = stats.stats  # type: ignore[attr-defined]
    rows = []
    for label, suffix, name in STAGES:
        cum = calls = 0.0
        for func, (_cc, nc, _tt, ct, _callers) in raw.items():
            if _match(func, suffix, name):
                cum += ct
                calls += nc
        if calls:
            rows.append({"stage": label, "cumulative_s": cum, "calls": int(calls),
                         "per_robot_ms": cum / robots * 1000})
    return rows


def profile(work: Path, n: int) -> dict[str, Any]:
    """cProfile (and pyinstrument, if installed) of generating n fresh variants in-process."""
    paths = make_variants(work / "profile_variants", n, 90000)
    # Warm the per-process caches first (Jinja environment, lazy imports), as the N-variant
    # run is warm after its first robot too.
    generate_in_process(make_variants(work / "profile_warm", 1, 99000), work / "profile_warm_out")
    prof = cProfile.Profile()
    prof.enable()
    generate_in_process(paths, work / "profile_out")
    prof.disable()
    stats = pstats.Stats(prof)
    text = io.StringIO()
    pstats.Stats(prof, stream=text).sort_stats("tottime").print_stats(25)
    result: dict[str, Any] = {"robots": n, "stages": stage_costs(stats, n),
                              "top_tottime": text.getvalue()}
    try:
        from pyinstrument import Profiler  # type: ignore[import-not-found]
    except ImportError:
        result["pyinstrument"] = "not installed (pip install pyinstrument for a call tree)"
        return result
    paths = make_variants(work / "profile_variants_pi", n, 95000)
    profiler = Profiler(interval=0.001)
    profiler.start()
    generate_in_process(paths, work / "profile_out_pi")
    profiler.stop()
    result["pyinstrument"] = profiler.output_text(unicode=False, color=False, show_all=False)
    return result


def _median_ms(fn: Callable[[], object], reps: int = 5) -> float:
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1000


def probes(work: Path) -> dict[str, Any]:
    """Warm, unprofiled timings of the suspected avoidable costs, with the generator's own
    functions (each probe is skipped if the function it needs has gone)."""
    import pinocchio as pin

    from generator import pipeline
    from generator.kinematics import derive as kinematics
    from generator.render import environment as render
    from generator.render import formatter, output, plot
    from generator.source import load

    found: dict[str, Any] = {}
    d = pipeline.describe(ROOT / "robots" / "omnicar")
    robot, kin = d.robot, d.kinematics
    assert robot is not None and kin is not None
    u = robot.urdf

    def probe(name: str, fn: Callable[[], object], reps: int = 5) -> None:
        try:
            found[name] = _median_ms(fn, reps)
        except Exception as exc:  # an API changed: report, do not fail the benchmark
            found[name] = f"skipped: {type(exc).__name__}: {exc}"

    probe("xacro_expand_omnicar_ms", lambda: load.expand_urdf(u.file, u.args, u.packages))
    probe("pinocchio_build_model_ms", lambda: pin.buildModelFromXML(robot.facts.xml))
    probe("pinocchio_build_model_freeflyer_ms",
          lambda: pin.buildModelFromXML(robot.facts.xml, pin.JointModelFreeFlyer()))
    probe("kinematics_derive_ms", lambda: kinematics.derive(robot))
    # How often one describe() of a new URDF builds a Pinocchio model.
    real = pin.buildModelFromXML
    count = [0]

    def counting(*a: object, **k: object) -> object:
        count[0] += 1
        return real(*a, **k)

    pin.buildModelFromXML = counting
    try:
        pipeline.describe(make_variants(work / "probe_variant", 1, 70000)[0])
    finally:
        pin.buildModelFromXML = real
    found["pinocchio_models_built_per_describe"] = count[0]
    probe("wheel_layout_svg_ms", lambda: plot.wheel_layout_svg(robot, kin))
    binary = getattr(formatter, "clang_format_binary", None)
    if binary is not None:
        exe = binary()
        probe("clang_format_process_startup_ms",
              lambda: subprocess.run([exe, "--version"], capture_output=True, check=True))
    cpp = {}
    for name in ("omnicar", "omniquad", "quadruped", "skidsteer"):
        pkg = ROOT / "generated" / name
        cpp[name] = {str(p.relative_to(pkg)): p.read_text(encoding="utf-8")
                     for p in sorted(pkg.rglob("*")) if p.suffix in (".hpp", ".cpp")}
    probe("format_cpp_one_robot_ms", lambda: formatter.format_cpp(cpp["omnicar"]))
    every = {f"{r}/{p}": t for r, files in cpp.items() for p, t in files.items()}
    probe("format_cpp_4_robots_one_call_ms", lambda: formatter.format_cpp(every))
    probe("format_cpp_4_robots_4_calls_ms",
          lambda: [formatter.format_cpp(files) for files in cpp.values()])
    blobs = {f"f{i}.txt": bytes(8192) for i in range(16)}
    n = [0]

    def write_fsync() -> None:
        n[0] += 1
        for rel, data in blobs.items():
            output.atomic_write(work / "fsync" / str(n[0]) / rel, data)

    def write_plain() -> None:
        n[0] += 1
        folder = work / "plain" / str(n[0])
        folder.mkdir(parents=True)
        for rel, data in blobs.items():
            tmp = folder / f".{rel}.tmp"
            tmp.write_bytes(data)
            os.replace(tmp, folder / rel)

    def write_one_sync() -> None:
        n[0] += 1
        folder = work / "onesync" / str(n[0])
        folder.mkdir(parents=True)
        temps = []
        for rel, data in blobs.items():
            tmp = folder / f".{rel}.tmp"
            tmp.write_bytes(data)
            temps.append((tmp, folder / rel))
        os.sync()  # one flush for the whole run, then the renames
        for tmp, final in temps:
            os.replace(tmp, final)

    probe("atomic_write_16_files_with_fsync_ms", write_fsync)
    probe("write_16_files_one_os_sync_then_rename_ms", write_one_sync)
    probe("write_16_files_rename_no_fsync_ms", write_plain)

    def jinja_cold() -> None:
        import jinja2

        env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(render.TEMPLATES)))
        env.filters.update(render.environment().filters)
        for t in env.list_templates(extensions=["j2"]):
            env.get_template(t)

    probe("jinja_new_environment_compile_all_templates_ms", jinja_cold, reps=3)
    return found


def cold_first_robot(work: Path) -> dict[str, float]:
    """In a fresh interpreter: imports, then the first robot, then a second one (warm)."""
    code = (
        "import time, sys; t0 = time.perf_counter();"
        f"sys.path.insert(0, {str(ROOT)!r});"
        "from benchmarks.generation import generate_in_process, make_variants;"
        "from pathlib import Path; import generator.pipeline, generator.render.assemble;"
        "t1 = time.perf_counter();"
        f"w = Path({str(work)!r});"
        "a = generate_in_process(make_variants(w / 'first1', 1, 80000), w / 'first_out1');"
        "b = generate_in_process(make_variants(w / 'first2', 1, 80001), w / 'first_out2');"
        "import json; print(json.dumps({'imports_s': t1 - t0, 'first_robot_s': a['total_s'],"
        " 'second_robot_s': b['total_s']}))"
    )
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                          check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])  # type: ignore[no-any-return]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", default="1,10,100,1000",
                        help="comma-separated variant counts (default 1,10,100,1000)")
    parser.add_argument("--repeat", type=int, default=3, help="fresh-process repetitions")
    parser.add_argument("--profile-robots", type=int, default=20,
                        help="variants in the profiled run (0: no profile)")
    parser.add_argument("--json", type=Path, help="write the results here")
    parser.add_argument("--target-variants", type=int, default=1000,
                        help="variants of the issue-25 targets run (0: skip it)")
    args = parser.parse_args(argv)
    counts = [int(x) for x in args.variants.split(",") if x]

    work = Path(tempfile.mkdtemp(prefix="mulinex-gen-bench-"))
    results: dict[str, Any] = {}
    step: Callable[[str], None] = lambda s: print(s, flush=True)  # noqa: E731
    try:
        step(f"fleet: generate (cold, warm) and check as fresh processes, x{args.repeat}")
        results["fleet"] = fleet(args.repeat, work)
        f = results["fleet"]
        step(f"  generate cold {f['generate_cold_s']['median']:.2f} s, warm "
             f"{f['generate_warm_s']['median']:.2f} s, check {f['check_s']['median']:.2f} s "
             f"(import generator.cli.main alone {f['import_generator_cli_s']['median']:.2f} s)")
        results["imports_s"] = import_times(work)
        step("  imports in a fresh check process: " + ", ".join(
            f"{k} {v:.2f} s" for k, v in sorted(results["imports_s"].items(),
                                                 key=lambda kv: -kv[1])))
        results["probes"] = probes(work)
        step("  probes (warm, unprofiled): " + ", ".join(
            f"{k} {v:.1f}" if isinstance(v, float) else f"{k} {v}"
            for k, v in results["probes"].items()))
        results["first_robot"] = cold_first_robot(work)
        fr = results["first_robot"]
        step(f"  fresh interpreter: imports {fr['imports_s']:.2f} s, first robot "
             f"{fr['first_robot_s']:.2f} s, second robot {fr['second_robot_s']:.2f} s")
        if args.target_variants > 10:
            step(f"issue-25 targets: CLI generate of 10 and {args.target_variants} variants "
                 "(-j 1, -j 2), no-change check vs start-up (fresh processes)")
            xacro = results["probes"].get("xacro_expand_omnicar_ms")
            results["targets"] = targets(work, args.target_variants, args.repeat,
                                         xacro if isinstance(xacro, float) else None)
            for key, value in results["targets"].items():
                step(f"  {key}: {value:.3f}" if isinstance(value, float) else
                     f"  {key}: {value}")
        step("variants in one process (describe + outputs + write):")
        results["variants"] = variants(counts, work)
        results["peak_rss_mb"] = peak_rss_mb(resource.RUSAGE_SELF)
        results["peak_rss_children_mb"] = peak_rss_mb(resource.RUSAGE_CHILDREN)
        if args.profile_robots > 0:
            step(f"profile: {args.profile_robots} variants in-process (cProfile"
                 " + pyinstrument if installed)")
            results["profile"] = profile(work, args.profile_robots)
            for row in results["profile"]["stages"]:
                step(f"  {row['stage']:<58} {row['per_robot_ms']:8.1f} ms/robot "
                     f"({row['calls']} calls)")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("PYTHONHASHSEED", "0")
    sys.exit(main())
