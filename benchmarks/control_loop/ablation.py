#!/usr/bin/env python3
"""What the suggested template changes would buy: apply them as text patches to a copy of the
generated omniquad package, rebuild the control-loop benchmark on each copy, run its
equivalence checks (outputs must stay equal) and time the generated cycle against the minimal.

  python benchmarks/control_loop/ablation.py [--rounds 3] [--work DIR]

Patches (cumulative in "all" and "all+inplace"):
  cfg      update(): read config_buffer_ only when config_sequence_ moved (no try-lock per cycle)
  atom     update(): load requests_ / deadline_misses_ before exchanging them (no RMW when 0)
  ref      update(): read reference_buffer_ only when an atomic reference_sequence_ moved
  san      core: branchless keep_finite() with a local invalid count
  inplace  adapter reads and sanitizes straight into the core's state (one pass, not two);
           core gains input(), add_invalid(), step()
A patch that no longer applies is reported (the template may already do it) and skipped.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


class Skip(Exception):
    pass


def sub(text: str, old: str, new: str) -> str:
    if old not in text:
        raise Skip(old.strip().splitlines()[0][:70])
    return text.replace(old, new, 1)


def p_cfg(c: str, h: str, k: str) -> tuple[str, str, str]:
    c = sub(c, "const ConfigInput * config = config_buffer_.readFromRT();",
            "const ConfigInput * config =\n"
            "    config_sequence_.load(std::memory_order_acquire) != applied_config_sequence_\n"
            "      ? config_buffer_.readFromRT() : nullptr;")
    return c, h, k


def p_atom(c: str, h: str, k: str) -> tuple[str, str, str]:
    c = sub(c, "in.requests = requests_.exchange(0, std::memory_order_acq_rel);",
            "in.requests = requests_.load(std::memory_order_relaxed) != 0U\n"
            "    ? requests_.exchange(0, std::memory_order_acq_rel) : std::uint8_t{0};")
    c = sub(c, "in.deadline_misses = deadline_misses_.exchange(0, std::memory_order_acq_rel);",
            "in.deadline_misses = deadline_misses_.load(std::memory_order_relaxed) != 0U\n"
            "    ? deadline_misses_.exchange(0, std::memory_order_acq_rel) : 0U;")
    return c, h, k


def p_ref(c: str, h: str, k: str) -> tuple[str, str, str]:
    h = sub(h, "std::atomic<std::uint64_t> applied_reference_sequence_{0};",
            "std::atomic<std::uint64_t> applied_reference_sequence_{0};\n"
            "  std::atomic<std::uint64_t> reference_sequence_{0};")
    c = sub(c, "  in.reference = reference_buffer_.readFromRT();\n  if (in.reference != nullptr) {",
            "  if (\n    reference_sequence_.load(std::memory_order_acquire) !=\n"
            "    applied_reference_sequence_.load(std::memory_order_relaxed)) {\n"
            "    in.reference = reference_buffer_.readFromRT();\n  }\n"
            "  if (in.reference != nullptr) {")
    return c, h, k


def p_san(c: str, h: str, k: str) -> tuple[str, str, str]:
    k = sub(k, """    for (std::size_t i = 0; i < N; ++i) {
      if (std::isfinite(in[i])) {
        last[i] = in[i];
      } else {
        ++counters_.invalid_state_values;
      }
    }""", """    std::uint64_t invalid = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double v = in[i];
      const bool finite = std::isfinite(v);
      last[i] = finite ? v : last[i];
      invalid += finite ? 0U : 1U;
    }
    counters_.invalid_state_values += invalid;""")
    return c, h, k


def p_inplace(c: str, h: str, k: str) -> tuple[str, str, str]:
    update = "  void update(double now, const State & measured, const Inputs & in, Commands & out)"
    k = sub(k, update + """
  {
    sanitize(measured);""", """  State & input() { return last_; }
  void add_invalid(std::uint64_t n) { counters_.invalid_state_values += n; }

""" + update + """
  {
    sanitize(measured);
    step(now, in, out);
  }

  void step(double now, const Inputs & in, Commands & out)
  {""")
    c = sub(c, """  auto get = [this](std::size_t index, double & value) {
    const std::optional<double> read = compat::read(state_interfaces_[index]);
    if (read.has_value()) {
      value = *read;  // otherwise keep the previous value
    }
  };""", """  std::uint64_t invalid = 0;
  auto get = [this, &invalid](std::size_t index, double & value) {
    const std::optional<double> read = compat::read(state_interfaces_[index]);
    const bool ok = read.has_value() && std::isfinite(*read);
    value = ok ? *read : value;  // otherwise keep the previous value
    invalid += ok ? 0U : 1U;
  };""")
    c = sub(c, "  get(kSystemBase + 1, s.cycle_duration);\n}",
            "  get(kSystemBase + 1, s.cycle_duration);\n  core_.add_invalid(invalid);\n}")
    c = sub(c, "  read_state(state_);\n  core::Inputs in;",
            "  read_state(core_.input());\n  core::Inputs in;")
    c = sub(c, "  core_.update(time.seconds(), state_, in, commands_);\n"
               "  write_commands(commands_);\n  publish(time, state_, commands_);",
            "  core_.step(time.seconds(), in, commands_);\n  write_commands(commands_);\n"
            "  publish(time, core_.input(), commands_);")
    return c, h, k


PATCHES = {"cfg": p_cfg, "atom": p_atom, "ref": p_ref, "san": p_san, "inplace": p_inplace}
VARIANTS = {"base": [], "cfg": ["cfg"], "atom": ["atom"], "ref": ["ref"], "san": ["san"],
            "all": ["cfg", "atom", "ref", "san"], "all+inplace": list(PATCHES)}


def prepare(work: Path, name: str, patches: list[str]) -> Path | None:
    dest = work / name.replace("+", "_") / "generated"
    shutil.rmtree(dest, ignore_errors=True)
    shutil.copytree(ROOT / "generated" / "omniquad", dest / "omniquad")
    pkg = dest / "omniquad" / "omniquad_controller"
    files = [pkg / "src" / "omniquad_controller.cpp",
             pkg / "include" / "omniquad_controller" / "omniquad_controller.hpp",
             pkg / "include" / "omniquad_controller" / "core.hpp"]
    texts = [f.read_text(encoding="utf-8") for f in files]
    for p in patches:
        try:
            texts = list(PATCHES[p](*texts))
        except Skip as exc:
            print(f"{name}: patch {p} does not apply ({exc}...): skipped")
            return None
    for f, t in zip(files, texts, strict=True):
        f.write_text(t, encoding="utf-8")
    build = dest.parent / "build"
    for cmd in (["cmake", "-S", str(HERE), "-B", str(build), f"-DMULINEX_GENERATED={dest}",
                 f"-DMULINEX_PYTHON={sys.executable}"],
                ["cmake", "--build", str(build), "-j2"]):
        subprocess.run(cmd, check=True, capture_output=True)
    return build / "control_loop_bench"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--work", type=Path)
    args = parser.parse_args()
    work = args.work or Path(tempfile.mkdtemp(prefix="mulinex-ablation-"))
    binaries = {}
    for name, patches in VARIANTS.items():
        binary = prepare(work, name, patches)
        if binary is None:
            continue
        check = subprocess.run([str(binary), "--check-cycles=50000", "--benchmark_filter=NONE"],
                               capture_output=True, text=True, check=False)
        bad = [x for x in check.stdout.splitlines() if x.startswith(("MISMATCH", "FAILED"))]
        print(f"{name}: outputs {'DIFFER: ' + bad[0] if bad else 'equal'}")
        if not bad:
            binaries[name] = binary
    taskset = ["taskset", "-c", "1"] if shutil.which("taskset") else []
    table: dict[str, dict[str, list[float]]] = {}
    for _ in range(args.rounds):
        for name, binary in binaries.items():
            filt = "omniquad/(active|homing)/(generated|minimal)"
            proc = subprocess.run([*taskset, str(binary), "--skip-check",
                                   f"--benchmark_filter={filt}", "--benchmark_repetitions=5",
                                   "--benchmark_min_time=0.2", "--benchmark_format=json",
                                   "--benchmark_report_aggregates_only=true"],
                                  capture_output=True, text=True, check=True)
            data = json.loads(proc.stdout[proc.stdout.index("{"):])
            for b in data["benchmarks"]:
                if b["aggregate_name"] == "median":
                    key = "/".join(b["run_name"].split("/")[1:3])
                    table.setdefault(name, {}).setdefault(key, []).append(b["cpu_time"])
    minimal = {sc: min(table["base"][f"{sc}/minimal"]) for sc in ("active", "homing")}
    print(f"\n{'variant':<13} {'active ns':>10} {'x minimal':>10} {'homing ns':>10} "
          f"{'x minimal':>10}   (best of the rounds' medians)")
    for name, rows in table.items():
        a, h = min(rows["active/generated"]), min(rows["homing/generated"])
        print(f"{name:<13} {a:>10.1f} {a / minimal['active']:>10.2f} {h:>10.1f} "
              f"{h / minimal['homing']:>10.2f}")
    print(f"{'minimal':<13} {minimal['active']:>10.1f} {'':>10} {minimal['homing']:>10.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
