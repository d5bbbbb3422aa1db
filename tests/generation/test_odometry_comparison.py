"""Side by side, for the same recorded wheel data: the generated core's pose odometry, the pose
ros2_controllers' diff_drive_controller and mecanum_drive_controller compute from it (their
odometry.cpp, reproduced below as formulas, not as code), and the closed-form pose of the
path driven.

The recorded data is written here: the wheel joint rates of each path (joint axes as in the
URDFs: the omnicar's right wheels turn about -y), read at 100 Hz as positions and velocities.
The generated core runs in tests/cpp/odometry_comparison/driver.cpp, compiled against
generated/omnicar and against the skidsteer generated with `publish.odometry: pose`.

The numbers (pose errors after each path) are printed with `pytest -s` and stated in
docs/odometry_comparison.md.
"""

from __future__ import annotations

import cmath
import math
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest
from generation_support import GENERATED, ROBOTS, ROOT

from generator.cli.main import main

pytestmark = pytest.mark.cpp

DRIVER = ROOT / "tests" / "cpp" / "odometry_comparison" / "driver.cpp"
DT = 0.01  # [s], the recorded rate (100 Hz)

# Geometry as the ros2_controllers parameters would be set for these robots (robot.yaml):
SKID_RADIUS, SKID_SEPARATION = 0.05, 0.35  # wheel_radius, wheel_separation
OMNI_RADIUS, OMNI_LX, OMNI_LY = 0.05, 0.235, 0.188  # wheels_radius; lx + ly is
# sum_of_robot_center_projection_on_X_Y_axis


@dataclass(frozen=True)
class Path_:
    robot: str
    twist: tuple[float, float, float]  # the body twist driven [m/s, m/s, rad/s]
    periods: int
    rates: dict[str, float]  # recorded wheel joint rates [rad/s]


PATHS = {
    # a full circle of radius 1 m (12.57 s > 4 pi s) on the skid-steer base
    "circle, skidsteer": Path_("skidsteer", (0.5, 0.0, 0.5), 1257, {
        "left_front_wheel_joint": 8.25, "left_rear_wheel_joint": 8.25,
        "right_front_wheel_joint": 11.75, "right_rear_wheel_joint": 11.75}),
    # the same circle on the mecanum omnicar
    "circle, omnicar": Path_("omnicar", (0.5, 0.0, 0.5), 1257, {
        "LF_WHEEL_JNT": 5.77, "LH_WHEEL_JNT": 5.77,
        "RF_WHEEL_JNT": -14.23, "RH_WHEEL_JNT": -14.23}),
    # an arc with a sideways component: 10 s of (0.4, 0.3, 0.5)
    "mecanum arc, omnicar": Path_("omnicar", (0.4, 0.3, 0.5), 1000, {
        "LF_WHEEL_JNT": -2.23, "LH_WHEEL_JNT": 9.77,
        "RF_WHEEL_JNT": -18.23, "RH_WHEEL_JNT": -6.23}),
}
Pose = tuple[float, float, float]  # x [m], y [m], yaw [rad]
START = 0.01  # [rad] every wheel's reading at the start (not 0: a delta must not hide it)


def closed_form(twist: tuple[float, float, float], t: float) -> tuple[float, float, float]:
    """The pose after `t` of the constant body twist from the origin (the exponential map)."""
    vx, vy, wz = twist
    th = wz * t
    if wz == 0.0:
        return vx * t, vy * t, 0.0
    s, c = math.sin(th), 2.0 * math.sin(0.5 * th) ** 2
    return (vx * s - vy * c) / wz, (vx * c + vy * s) / wz, th


def readings(path: Path_) -> list[tuple[float, dict[str, float], dict[str, float]]]:
    """(t, positions, velocities) as the hardware reports them, the first the reset's."""
    out = []
    for k in range(path.periods + 1):
        t = k * DT
        out.append((t, {n: START + r * t for n, r in path.rates.items()}, dict(path.rates)))
    return out


def diff_drive(path: Path_) -> list[Pose]:
    """diff_drive_controller (position feedback): per period the mean position delta of each
    side times the radius is an arc length; linear = (l + r) / 2, angular = (r - l) /
    wheel_separation; integrateExact: the arc r = linear / angular between the two headings,
    or Runge-Kutta 2 (the mid-period heading) when |angular| < 1e-6."""
    x = y = th = 0.0
    data = readings(path)
    poses = [(x, y, th)]

    def side(p: dict[str, float], prefix: str) -> float:
        values = [v for n, v in p.items() if n.startswith(prefix)]
        return sum(values) / len(values) * SKID_RADIUS

    left_old, right_old = side(data[0][1], "left"), side(data[0][1], "right")
    for _, p, _ in data[1:]:
        left, right = side(p, "left"), side(p, "right")
        dl, dr = left - left_old, right - right_old
        left_old, right_old = left, right
        linear, angular = 0.5 * (dl + dr), (dr - dl) / SKID_SEPARATION
        if abs(angular) < 1e-6:
            x += linear * math.cos(th + 0.5 * angular)
            y += linear * math.sin(th + 0.5 * angular)
            th += angular
        else:
            r, old = linear / angular, th
            th += angular
            x += r * (math.sin(th) - math.sin(old))
            y += -r * (math.cos(th) - math.cos(old))
        poses.append((x, y, th))
    return poses


# mecanum_drive_controller's wheel order (front left, rear left, rear right, front right) and
# the sign that turns the omnicar's joint rates into its forward wheel rates (URDF axes).
MECANUM_WHEELS = (("LF_WHEEL_JNT", 1.0), ("LH_WHEEL_JNT", 1.0), ("RH_WHEEL_JNT", -1.0),
                  ("RF_WHEEL_JNT", -1.0))


def mecanum_twist(v: dict[str, float]) -> tuple[float, float, float]:
    """mecanum_drive_controller's FK: r/4 (fl + rl + rr + fr), r/4 (-fl + rl - rr + fr),
    r / (4 (lx + ly)) (-fl - rl + rr + fr) (base frame offset 0)."""
    fl, rl, rr, fr = (sign * v[name] for name, sign in MECANUM_WHEELS)
    r = OMNI_RADIUS
    return (0.25 * r * (fl + rl + rr + fr), 0.25 * r * (-fl + rl - rr + fr),
            0.25 * r / (OMNI_LX + OMNI_LY) * (-fl - rl + rr + fr))


def mecanum_drive(path: Path_) -> list[Pose]:
    """mecanum_drive_controller (velocity feedback): the heading first, yaw += wz dt; then the
    position by forward Euler in the new heading, p += R(yaw) (vx, vy) dt."""
    x = y = th = 0.0
    poses = [(x, y, th)]
    for _, _, v in readings(path)[1:]:
        vx, vy, wz = mecanum_twist(v)
        th += wz * DT
        x += (math.cos(th) * vx - math.sin(th) * vy) * DT
        y += (math.sin(th) * vx + math.cos(th) * vy) * DT
        poses.append((x, y, th))
    return poses


def mecanum_series(path: Path_) -> tuple[float, float, float]:
    """mecanum_drive() in closed form for a constant twist: p_N = (vx + i vy) dt
    sum_{k=1..N} e^{i k d}, d = wz dt, a geometric series."""
    vx, vy, wz = path.twist
    d, n = wz * DT, path.periods
    step = cmath.exp(1j * d)
    p = complex(vx, vy) * DT * step * (1 - cmath.exp(1j * n * d)) / (1 - step)
    return p.real, p.imag, n * d


def error(pose: Pose, truth: Pose) -> tuple[float, float]:
    """(position error [m], yaw error [rad])."""
    return (math.hypot(pose[0] - truth[0], pose[1] - truth[1]),
            abs(math.remainder(pose[2] - truth[2], 2.0 * math.pi)))


# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def drivers(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The driver compiled against the omnicar's core and a skidsteer's with pose odometry."""
    if shutil.which("g++") is None:
        pytest.skip("g++ is not installed")
    root = tmp_path_factory.mktemp("odometry_comparison")
    shutil.copytree(ROBOTS / "skidsteer", root / "robots" / "skidsteer")
    yaml_path = root / "robots" / "skidsteer" / "robot.yaml"
    text = yaml_path.read_text(encoding="utf-8")
    assert "  odometry: true\n" in text
    yaml_path.write_text(text.replace("  odometry: true\n", "  odometry: pose\n"), encoding="utf-8")
    assert main(["generate", "-q", "--out", str(root / "generated"), str(yaml_path)]) == 0
    includes = {"skidsteer": root / "generated/skidsteer/skidsteer_controller/include",
                "omnicar": GENERATED / "omnicar/omnicar_controller/include"}
    jobs = {}
    for robot, include in includes.items():
        exe = root / f"driver_{robot}"
        jobs[robot] = (exe, subprocess.Popen(
            ["g++", "-std=c++17", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
             f"-I{include}", f"-DMULINEX_NAMESPACE={robot}_controller",
             f'-DMULINEX_CORE_HEADER="{robot}_controller/core.hpp"', str(DRIVER), "-o", str(exe)],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
    for robot, (_, proc) in jobs.items():
        out, _ = proc.communicate(timeout=600)
        assert proc.returncode == 0, f"{robot}: {out}"
    return {robot: exe for robot, (exe, _) in jobs.items()}


def run_driver(exe: Path, script: str) -> list[list[str]]:
    result = subprocess.run([str(exe)], input=script, capture_output=True, text=True, check=True,
                            timeout=120)
    return [line.split() for line in result.stdout.splitlines()]


def ours(exe: Path, path: Path_, source: str) -> list[Pose]:
    """The generated core's pose after every reading (the first: the reset's, the origin)."""
    lines = [f"source {source}"]
    names = list(path.rates)
    for t, p, v in readings(path):
        lines.append(f"t {t!r} " + " ".join(repr(p[n]) for n in names) + " "
                     + " ".join(repr(v[n]) for n in names))
        lines.append("end")
    out = run_driver(exe, "\n".join(lines) + "\n")
    assert len(out) == path.periods + 1 and all(o[0] == "pose" for o in out)
    return [(float(o[1]), float(o[2]), float(o[3])) for o in out]


@dataclass(frozen=True)
class Errors:
    final: tuple[float, float]  # (position [m], yaw [rad]) at the end of the path
    largest: tuple[float, float]  # the largest of each along the path


def errors(poses: list[Pose], path: Path_) -> Errors:
    each = [error(p, closed_form(path.twist, k * DT)) for k, p in enumerate(poses)]
    return Errors(each[-1], (max(e[0] for e in each), max(e[1] for e in each)))


@pytest.fixture(scope="module")
def results(drivers: dict[str, Path]) -> dict[str, dict[str, Errors]]:
    """path -> estimator -> its errors against the closed form."""
    table: dict[str, dict[str, Errors]] = {}
    for name, path in PATHS.items():
        row = {f"ours ({s})": errors(ours(drivers[path.robot], path, s), path)
               for s in ("position", "velocity")}
        if path.robot == "skidsteer":
            row["diff_drive_controller"] = errors(diff_drive(path), path)
        else:
            row["mecanum_drive_controller"] = errors(mecanum_drive(path), path)
        table[name] = row
    print()
    for name, row in table.items():
        for who, e in row.items():
            print(f"odometry comparison: {name:<21} {who:<25} end {e.final[0]:.2e} m "
                  f"{e.final[1]:.2e} rad, largest {e.largest[0]:.2e} m {e.largest[1]:.2e} rad")
    return table


def test_the_recorded_rates_are_the_robots_own(drivers: dict[str, Path]) -> None:
    """The data is what each robot's wheels do on its path: the core's IK of the twist gives
    the recorded joint rates (rounding: the literals carry 1e-12 of the IK's arithmetic)."""
    for name, path in PATHS.items():
        (line,) = run_driver(drivers[path.robot], "ik " + " ".join(map(repr, path.twist)) + "\n")
        ik = dict(zip(line[1::2], map(float, line[2::2]), strict=True))
        assert ik.keys() == path.rates.keys(), name
        for joint, rate in path.rates.items():
            assert ik[joint] == pytest.approx(rate, abs=1e-12), (name, joint)


def test_the_reproduced_formulas_are_the_controllers() -> None:
    """The reproductions do what their docstrings say: mecanum_drive_controller's FK maps the
    recorded rates to the twist driven, and its integration equals its geometric series;
    diff_drive_controller's arcs are exact on a circle (rounding over 1257 periods, 1e-9)."""
    for name, path in PATHS.items():
        if path.robot == "omnicar":
            assert mecanum_twist(path.rates) == pytest.approx(path.twist, abs=1e-12), name
            assert mecanum_drive(path)[-1] == pytest.approx(mecanum_series(path), abs=1e-9), name
    circle = PATHS["circle, skidsteer"]
    e = errors(diff_drive(circle), circle)
    assert e.largest[0] < 1e-9 and e.largest[1] < 1e-9, e


def test_our_pose_is_the_closed_form_on_every_path(
        results: dict[str, dict[str, Errors]]) -> None:
    """The exponential map over each period is exact for a constant twist: what is left is
    rounding, everywhere along the path (test_odometry.cpp's rounding_bound gives a few 1e-11
    for these lengths; 1e-9)."""
    for name, row in results.items():
        for who in ("ours (position)", "ours (velocity)"):
            e = row[who]
            assert e.largest[0] < 1e-9 and e.largest[1] < 1e-9, (name, who, e)


def test_mecanum_drive_controllers_euler_drifts(
        results: dict[str, dict[str, Errors]]) -> None:
    """Forward Euler in the updated heading is first order: its position error after the path
    is about half a period's chord per unit of heading, millimetres here, and its heading is
    exact (a sum of equal increments)."""
    for name in ("circle, omnicar", "mecanum arc, omnicar"):
        e = results[name]["mecanum_drive_controller"]
        dp, path = e.final[0], PATHS[name]
        speed = math.hypot(path.twist[0], path.twist[1])
        # |sum_k e^{ikd} d - integral| -> the chord of the path times d/2 for small d: the
        # error is speed dt / 2 times |1 - e^{i wz t}| (the first-order term of the series)
        chord = abs(1 - cmath.exp(1j * path.twist[2] * path.periods * DT))
        assert dp == pytest.approx(0.5 * speed * DT * chord, rel=1e-3), (name, dp)
        # the largest: half a circle from the start, where the chord is 2 (speed dt)
        assert e.largest[0] == pytest.approx(speed * DT, rel=1e-3), (name, e)
        assert e.largest[1] < 1e-9
