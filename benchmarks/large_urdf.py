"""Validating a large URDF costs a small multiple of expanding it with xacro.

A differential base with four wheels carries N payload links (inertial, visual, collision,
each on a fixed joint) written out in a .urdf.xacro file of about SIZE megabytes. For each
size, in a fresh process: the whole `validate` of a robot.yaml using it (xacro included) and
the process's peak memory at its end, then the expansion alone as the `xacro` command does it
(`ratio` = validate / xacro) and as validate does it (`load.expand`, with the garbage
collector paused: `/expand`).

    .venv/bin/python benchmarks/large_urdf.py            # 1 MB and 20 MB
    .venv/bin/python benchmarks/large_urdf.py --sizes 1  # one size
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

WHEEL = """  <link name="{side}_{end}_wheel">
    <collision><origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
  </link>
  <joint name="{side}_{end}_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="{side}_{end}_wheel"/>
    <origin xyz="{x} {y} -0.04"/><axis xyz="0 1 0"/><limit effort="10" velocity="30"/>
  </joint>
"""
PAYLOAD = """  <link name="payload_{i}">
    <inertial><mass value="0.1"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <visual><origin xyz="0 0 0.01"/><geometry><box size="0.01 0.01 0.01"/></geometry></visual>
  </link>
  <joint name="payload_{i}_joint" type="fixed">
    <parent link="{parent}"/><child link="payload_{i}"/><origin xyz="0.001 0 0"/>
  </joint>
"""
PAYLOAD_BYTES = len(PAYLOAD.format(i=5000, parent="payload_4999"))  # about, per payload link
DESCRIPTION = """schema_version: 1
name: large
urdf: {file: large.urdf.xacro}
wheels:
  drive: differential
  joints: {LEFT: [left_front_wheel_joint, left_rear_wheel_joint],
           RIGHT: [right_front_wheel_joint, right_rear_wheel_joint]}
hardware: {profile: mock}
"""


def write_robot(directory: Path, megabytes: float) -> Path:
    parts = ['<?xml version="1.0"?>\n'
             '<robot name="large" xmlns:xacro="http://www.ros.org/wiki/xacro">\n',
             '  <xacro:property name="m" value="10.0"/>\n',
             '  <link name="base_link"><inertial><mass value="${m}"/>'
             '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>\n']
    for side, y in (("left", 0.175), ("right", -0.175)):
        for end, x in (("front", 0.235), ("rear", -0.235)):
            parts.append(WHEEL.format(side=side, end=end, x=x, y=y))
    size, i = sum(map(len, parts)), 0
    while size < megabytes * 1e6:
        parts.append(PAYLOAD.format(i=i, parent="base_link" if i == 0 else f"payload_{i - 1}"
                                    if i % 100 else "base_link"))
        size += len(parts[-1])
        i += 1
    parts.append("</robot>\n")
    (directory / "large.urdf.xacro").write_text("".join(parts), encoding="utf-8")
    (directory / "robot.yaml").write_text(DESCRIPTION, encoding="utf-8")
    return directory / "robot.yaml"


def run_xacro(file: Path) -> str:
    """What the `xacro` command does with `file`: process it, print it pretty."""
    import xacro

    return str(xacro.process_file(str(file)).toprettyxml(indent="  "))


def measure(description: Path) -> dict[str, float]:
    """Run in a fresh process: validate time, then xacro's and load.expand's time (after, so
    the peak RSS is validate's), peak RSS."""
    from generator.pipeline import describe
    from generator.source.load import expand

    start = time.perf_counter()
    result = describe(description)
    validate_s = time.perf_counter() - start
    errors = [d.format() for d in result.diagnostics if d.is_error]
    if errors:
        raise SystemExit("\n".join(errors[:5]))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    del result
    start = time.perf_counter()
    run_xacro(description.parent / "large.urdf.xacro")
    xacro_s = time.perf_counter() - start
    start = time.perf_counter()
    expand(description.parent / "large.urdf.xacro", {}, {})
    expand_s = time.perf_counter() - start
    return {"xacro_s": round(xacro_s, 3), "expand_s": round(expand_s, 3),
            "validate_s": round(validate_s, 3), "ratio": round(validate_s / xacro_s, 2),
            "ratio_expand": round(validate_s / expand_s, 2), "peak_rss_mb": round(peak, 1)}


def run(sizes: list[float]) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    for megabytes in sizes:
        with tempfile.TemporaryDirectory() as tmp:
            description = write_robot(Path(tmp), megabytes)
            links = description.parent.joinpath("large.urdf.xacro").read_text().count("<link ")
            proc = subprocess.run([sys.executable, __file__, "--measure", str(description)],
                                  capture_output=True, text=True, check=False)
            if proc.returncode != 0:
                raise SystemExit(proc.stderr or proc.stdout)
            out[f"{megabytes:g}MB"] = {"links": links, **json.loads(proc.stdout)}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=float, nargs="+", default=[1.0, 20.0])
    parser.add_argument("--measure", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.measure is not None:
        print(json.dumps(measure(args.measure)))
        return
    results = run(args.sizes)
    print(f"{'size':>6} {'links':>7} {'xacro [s]':>10} {'expand [s]':>11} {'validate [s]':>13} "
          f"{'ratio':>6} {'/expand':>8} {'peak [MB]':>10}")
    for size, r in results.items():
        print(f"{size:>6} {r['links']:>7} {r['xacro_s']:>10} {r['expand_s']:>11} "
              f"{r['validate_s']:>13} {r['ratio']:>6} {r['ratio_expand']:>8} "
              f"{r['peak_rss_mb']:>10}")


if __name__ == "__main__":
    main()
