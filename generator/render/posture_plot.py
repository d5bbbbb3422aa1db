"""Top views of the wheel layout at several postures, side by side (SVG written directly, as
generator.render.plot): where each wheel touches the ground at that posture, which way a positive
joint rate drives it, the contact roller axis (mecanum), lx/ly and the conditioning. All
panels share one scale so the contacts visibly move between postures.
"""

from __future__ import annotations

from collections.abc import Sequence

from generator.base.literals import human
from generator.kinematics.derive import Kinematics
from generator.kinematics.posture_report import PostureResult
from generator.model import drives
from generator.model.robot import Robot
from generator.render.environment import xml_text
from generator.render.plot import Canvas, marker

PANEL, HEIGHT, TOP = 420, 490, 80
BLUE, ORANGE, GREY, RED = "#1f77b4", "#ff7f0e", "#888888", "#d62728"


def _panel(kin: Kinematics, result: PostureResult, left: float, scale: float) -> list[str]:
    rollers = drives.DRIVES[kin.drive].rollers
    canvas = Canvas(scale, origin=(left + PANEL / 2, TOP + (HEIGHT - TOP - 60) / 2))
    metres = 1.0 / scale  # drawn lengths below are in pixels
    ev = result.ev
    out = [f'<text x="{canvas.origin[0]:.2f}" y="{TOP - 18}" font-size="13" '
           f'text-anchor="middle">{xml_text(result.label)}</text>']
    canvas.dot((0.0, 0.0), 3, GREY)
    for k, g in enumerate(kin.geometry):
        x, y = float(ev.contacts[0, k]), float(ev.contacts[1, k])
        d = ev.axes[:, k]
        rolling = (d[1], -d[0])  # a x z, in the ground plane (the sign of a positive rate)
        if rollers:
            c = ev.slip_directions[:, k] * 22.0 * metres
            canvas.line((x - c[0], y - c[1]), (x + c[0], y + c[1]), ORANGE, 5.0,
                        ' stroke-linecap="round" stroke-opacity="0.8"')
        canvas.arrow((x, y), (x + rolling[0] * 30 * metres, y + rolling[1] * 30 * metres), BLUE)
        canvas.dot((x, y), 3.5)
        label_y = y + (14 if y >= 0 else -22) * metres
        canvas.text((x, label_y), f"{g.wheel.position} ({x:+.3f}, {y:+.3f})")
    lx, ly = ev.arms()
    verdict = " ILL-CONDITIONED" if result.ill_conditioned else ""
    legend = [f"lx {human(lx)} m, ly {human(ly)} m",
              f"conditioning {human(ev.conditioning)}{verdict}",
              f"contact plane tilt {result.plane_tilt_deg:.1f} deg"]
    for i, line in enumerate(legend):
        color = RED if verdict and i == 1 else "black"
        out.append(f'<text x="{left + 14:.2f}" y="{HEIGHT - 46 + 15 * i}" font-size="11" '
                   f'font-family="DejaVu Sans Mono, monospace" fill="{color}">'
                   f"{xml_text(line)}</text>")
    return out + canvas.items


def postures_svg(robot: Robot, kin: Kinematics, results: Sequence[PostureResult]) -> str:
    rollers = drives.DRIVES[kin.drive].rollers
    """One panel per posture result, left to right."""
    span = max((max(abs(float(r.ev.contacts[0].max())), abs(float(r.ev.contacts[0].min())),
                    abs(float(r.ev.contacts[1].max())), abs(float(r.ev.contacts[1].min())))
                for r in results), default=0.3) or 0.3
    scale = (min(PANEL, HEIGHT - TOP - 60) / 2 - 40) / span
    width = PANEL * max(1, len(results))
    items: list[str] = []
    for i, result in enumerate(results):
        items += _panel(kin, result, i * PANEL, scale)
        if i:
            items.append(f'<line x1="{i * PANEL}" y1="{TOP - 40}" x2="{i * PANEL}" '
                         f'y2="{HEIGHT - 10}" stroke="{GREY}" stroke-dasharray="4 3"/>')
    head = [
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{HEIGHT}" '
        f'viewBox="0 0 {width} {HEIGHT}" font-family="DejaVu Sans, sans-serif">',
        f"<defs>{marker(BLUE)}</defs>",
        f'<rect width="{width}" height="{HEIGHT}" fill="white"/>',
        f'<text x="{width / 2:g}" y="18" font-size="14" text-anchor="middle">'
        f"{xml_text(robot.name)}: wheel contacts at {len(results)} posture"
        f"{'s' if len(results) != 1 else ''} (top view of {xml_text(robot.urdf.base_link)}, "
        "one scale)</text>",
        f'<text x="{width / 2:g}" y="34" font-size="11" text-anchor="middle" fill="{GREY}">'
        "blue: a positive joint rate drives this way"
        + ("; orange: contact roller axis" if rollers else "") + "</text>",
    ]
    return "\n".join([*head, *items, "</svg>"]) + "\n"
