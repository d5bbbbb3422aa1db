#!/usr/bin/env python3
"""Write the real ROS 2 Jazzy C++ message headers the publishing benchmark fills, at bench time.

The message structs are rosidl_generator_cpp's own output, so that filling and copying a
message costs in the benchmark what it costs in the controller:
  * std_msgs, geometry_msgs and builtin_interfaces: the headers the ROS 2 Jazzy wheels from
    PyPI install (the venv of tools/ros2env.py),
  * the robot's messages package (generated/<package>/msg/*.msg) and nav_msgs/Odometry,
    tf2_msgs/TFMessage (which no wheel ships; their definitions below are the upstream
    fields): generated here with rosidl_generator_cpp from the same venv.
Nothing is written outside `--out`; nothing of it is committed.

    messages.py --generated generated --out BUILD/messages   # prints the -I folders, one a line
"""

from __future__ import annotations

import argparse
import pathlib
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import ros2env  # noqa: E402

# The standard messages the adapter publishes that no PyPI wheel ships (field for field).
MISSING = {
    "nav_msgs": {"Odometry": "std_msgs/Header header\nstring child_frame_id\n"
                             "geometry_msgs/PoseWithCovariance pose\n"
                             "geometry_msgs/TwistWithCovariance twist\n"},
    "tf2_msgs": {"TFMessage": "geometry_msgs/TransformStamped[] transforms\n"},
}

GENERATE = """
import pathlib, sys
from rosidl_generator_cpp.cli import GenerateCpp
package, source, share, out = sys.argv[1:5]
files = [f"{source}:msg/{p.name}" for p in sorted(pathlib.Path(source, "msg").glob("*.msg"))]
GenerateCpp("cpp").generate(package, files, [share, pathlib.Path(source).parent.as_posix()],
                            pathlib.Path(out))
"""


def generate(venv: pathlib.Path, package: str, source: pathlib.Path, out: pathlib.Path) -> None:
    target = out / package / package
    if (target / "msg").is_dir():
        return
    env = {"AMENT_PREFIX_PATH": str(venv), "PATH": f"{venv / 'bin'}:/usr/bin:/bin"}
    done = subprocess.run([str(venv / "bin" / "python"), "-c", GENERATE, package, str(source),
                           str(venv / "share"), str(target)], capture_output=True, text=True,
                          check=False, env=env)
    if done.returncode != 0 or not (target / "msg").is_dir():
        raise SystemExit(f"messages.py: rosidl_generator_cpp failed for {package}:\n"
                         f"{done.stdout[-2000:]}{done.stderr[-2000:]}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generated", type=pathlib.Path, required=True)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    args = parser.parse_args()
    try:
        venv = ros2env.ensure()
    except ros2env.Ros2EnvError as exc:
        print(f"messages.py: no ROS 2 Jazzy venv: {exc}", file=sys.stderr)
        return 1
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for package, messages in MISSING.items():
            folder = pathlib.Path(tmp) / package / "msg"
            folder.mkdir(parents=True)
            for name, definition in messages.items():
                (folder / f"{name}.msg").write_text(definition, encoding="utf-8")
            generate(venv, package, folder.parent, args.out)
        for msg in sorted(args.generated.glob("*/msg")):
            if any(msg.glob("*.msg")):
                generate(venv, msg.parent.name, msg.parent, args.out)
    folders = [*sorted(p for p in (venv / "include").iterdir() if p.is_dir()),
               *sorted(p for p in args.out.iterdir() if p.is_dir())]
    print("\n".join(str(f) for f in folders))
    return 0


if __name__ == "__main__":
    sys.exit(main())
