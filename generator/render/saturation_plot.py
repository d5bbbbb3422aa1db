"""Wheel saturation drawn: the path of a twist that asks twice what the binding wheel can do,
driven with each wheel clamped alone beside the whole twist scaled (the controller's
`wheels.saturation: scale_twist`), as SVG written directly (as generator.render.plot).

The case is computed here, from the robot's fixed IK/FK and its wheels' velocity limits: the
commanded twist is 1 on every axis the drive has (vx, vy, wz), scaled so that the wheel
closest to its limit is asked for twice it. Scaling the twist by s = min_i w_max,i / |w_i|
(exactly 1/2 here) keeps the direction of motion and the curvature: the robot drives the
commanded curve, slower. Clamping each wheel alone gives the twist FK(clamp(J t)), which
generally bends the path (the README quotes both curvatures). Each path is the exact SE(2)
integral of its constant twist over one half turn of the scaled one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from generator.kinematics.derive import Kinematics
from generator.model import drives
from generator.model.robot import Robot
from generator.render.environment import xml_text
from generator.render.plot import HEIGHT, MARGIN, WIDTH, Canvas

BLUE, ORANGE, GREY = "#1f77b4", "#ff7f0e", "#888888"
OVERDRIVE = 2.0  # the binding wheel is asked for this many times its limit
SAMPLES = 96  # points per drawn path


@dataclass(frozen=True)
class SaturationCase:
    commanded: tuple[float, float, float]  # (vx, vy, wz) asked for
    scaled: tuple[float, float, float]  # what scale_twist drives (= commanded / OVERDRIVE)
    clamped: tuple[float, float, float]  # FK of the wheel rates clamped one by one
    duration: float  # [s] the drawn time: half a turn of the scaled twist

    @staticmethod
    def curvature(t: Sequence[float]) -> float:
        """wz / |v| [1/m]: the path's curvature (inf when the robot turns on the spot)."""
        speed = math.hypot(t[0], t[1])
        return t[2] / speed if speed > 0.0 else math.inf

    @staticmethod
    def heading(t: Sequence[float]) -> float:
        """[deg] the direction of motion in the body frame."""
        return math.degrees(math.atan2(t[1], t[0]))


def saturation_case(kin: Kinematics, limits: Sequence[float]) -> SaturationCase | None:
    """The case for the fixed IK `kin.ik` (rows) and FK with the wheels' limits [rad/s]; None
    without an IK, or when a wheel has no limit."""
    if not kin.ik or not kin.fk or len(limits) != len(kin.ik) or \
            not all(math.isfinite(w) and w > 0.0 for w in limits):
        return None
    axes = drives.DRIVES[kin.drive].columns
    unit = [1.0 if c in axes else 0.0 for c in range(3)]
    rates = [sum(row[c] * unit[c] for c in range(3)) for row in kin.ik]
    ratio = max(abs(w) / limit for w, limit in zip(rates, limits, strict=True))
    commanded = tuple(OVERDRIVE * u / ratio for u in unit)
    asked = [sum(row[c] * commanded[c] for c in range(3)) for row in kin.ik]
    clipped = [max(-limit, min(limit, w)) for w, limit in zip(asked, limits, strict=True)]
    clamped = tuple(sum(kin.fk[r][i] * clipped[i] for i in range(len(clipped)))
                    for r in range(3))
    scaled = tuple(c / OVERDRIVE for c in commanded)
    duration = math.pi / abs(scaled[2]) if scaled[2] != 0.0 else 2.0
    return SaturationCase(_triple(commanded), _triple(scaled), _triple(clamped), duration)


def _triple(t: Sequence[float]) -> tuple[float, float, float]:
    return (float(t[0]), float(t[1]), float(t[2]))


def pose_after(t: Sequence[float], tau: float) -> tuple[float, float]:
    """(x, y) after driving the constant body twist `t` for `tau` seconds from the origin: the
    exponential map of SE(2), its series for a small rotation."""
    vx, vy, wz = t
    th = wz * tau
    if abs(th) < 1e-9:
        return vx * tau, vy * tau
    s, c = math.sin(th), math.cos(th)
    return (vx * s - vy * (1.0 - c)) / wz, (vx * (1.0 - c) + vy * s) / wz


def _path(t: Sequence[float], duration: float) -> list[tuple[float, float]]:
    return [pose_after(t, duration * k / SAMPLES) for k in range(SAMPLES + 1)]


def saturation_svg(robot: Robot, case: SaturationCase) -> str:
    scaled, clamped = _path(case.scaled, case.duration), _path(case.clamped, case.duration)
    xs = [p[0] for p in (*scaled, *clamped)] + [0.0]
    ys = [p[1] for p in (*scaled, *clamped)] + [0.0]
    span = max(max(xs) - min(xs), max(ys) - min(ys)) or 1.0
    scale = (min(WIDTH, HEIGHT - 90) - 2 * MARGIN) / span
    middle = ((max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2)
    canvas = Canvas(scale, origin=(WIDTH / 2 - middle[0] * scale,
                                   (HEIGHT - 30) / 2 + middle[1] * scale))
    (ox, oy), k = canvas.origin, canvas.scale  # canvas.px of every point, inline
    for path, color, width in ((scaled, BLUE, 3.0), (clamped, ORANGE, 2.0)):
        points = " ".join([f"{ox + x * k:.2f},{oy - y * k:.2f}" for x, y in path])
        canvas.items.append(f'<polyline points="{points}" fill="none" stroke="{color}" '
                            f'stroke-width="{width:g}"/>')
    canvas.dot((0.0, 0.0), 4)
    canvas.text((0.0, -12 / scale), "start", 11)
    lines = ["(vx, vy, wz)", _describe("asked", case.commanded),
             _describe("scaled", case.scaled), _describe("clamped", case.clamped)]
    head = [
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
        f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="DejaVu Sans, sans-serif">',
        f'<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>',
        f'<text x="{WIDTH / 2:g}" y="22" font-size="14" text-anchor="middle">'
        f"{xml_text(robot.name)}: a twist asking {OVERDRIVE:g}x the binding wheel's limit, "
        f"{case.duration:.2f} s</text>",
        f'<text x="{WIDTH / 2:g}" y="40" font-size="11" text-anchor="middle" fill="{BLUE}">'
        "blue: the twist scaled (scale_twist): the curve asked for, slower</text>",
        f'<text x="{WIDTH / 2:g}" y="55" font-size="11" text-anchor="middle" fill="{ORANGE}">'
        "orange: each wheel clamped alone (clamp_wheels)</text>",
    ]
    legend = [f'<text x="12" y="{HEIGHT - 12 - 14 * (len(lines) - 1 - i)}" font-size="11" '
              f'font-family="DejaVu Sans Mono, monospace">{xml_text(line)}</text>'
              for i, line in enumerate(lines)]
    return "\n".join([*head, *canvas.items, *legend, "</svg>"]) + "\n"


def _describe(label: str, t: Sequence[float]) -> str:
    curvature = SaturationCase.curvature(t)
    bend = f"{curvature:+.4f} 1/m" if math.isfinite(curvature) else "on the spot"
    return (f"{label} ({t[0]:+.3f} m/s, {t[1]:+.3f} m/s, {t[2]:+.3f} rad/s) "
            f"heading {SaturationCase.heading(t):+.2f} deg, curvature {bend}")
