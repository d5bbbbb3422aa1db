"""Top views of the wheel layout at several postures, side by side (SVG written directly, as
generator.plot): where each wheel touches the ground at that posture, which way a positive
joint rate drives it, the contact roller axis (mecanum), lx/ly and the conditioning. All
panels share one scale so the contacts visibly move between postures.
"""

from __future__ import annotations

from collections.abc import Sequence

from generator.kinematics import Kinematics
from generator.literals import human
from generator.model import Robot
from generator.posture_report import PostureResult
from generator.render import xml_text

PANEL, HEIGHT, TOP = 420, 490, 80
BLUE, ORANGE, GREY, RED = "#1f77b4", "#ff7f0e", "#888888", "#d62728"


def _panel(kin: Kinematics, result: PostureResult, left: float, scale: float) -> list[str]:
    cx, cy = left + PANEL / 2, TOP + (HEIGHT - TOP - 60) / 2

    def px(x: float, y: float) -> tuple[float, float]:
        return cx + x * scale, cy - y * scale

    ev = result.ev
    out = [f'<text x="{cx:.2f}" y="{TOP - 18}" font-size="13" text-anchor="middle">'
           f"{xml_text(result.label)}</text>"]
    ox, oy = px(0.0, 0.0)
    out.append(f'<circle cx="{ox:.2f}" cy="{oy:.2f}" r="3" fill="{GREY}"/>')
    for k, g in enumerate(kin.geometry):
        x, y = float(ev.contacts[0, k]), float(ev.contacts[1, k])
        a, b = px(x, y)
        d = ev.axes[:, k]
        rolling = (d[1], -d[0])  # a x z, in the ground plane (the sign of a positive rate)
        if kin.drive == "mecanum":
            c = ev.slip_directions[:, k]
            h = 22.0
            out.append(f'<line x1="{a - c[0] * h:.2f}" y1="{b + c[1] * h:.2f}" '
                       f'x2="{a + c[0] * h:.2f}" y2="{b - c[1] * h:.2f}" stroke="{ORANGE}" '
                       'stroke-width="5" stroke-linecap="round" stroke-opacity="0.8"/>')
        out.append(f'<line x1="{a:.2f}" y1="{b:.2f}" x2="{a + rolling[0] * 30:.2f}" '
                   f'y2="{b - rolling[1] * 30:.2f}" stroke="{BLUE}" stroke-width="2" '
                   'marker-end="url(#posture-head)"/>')
        out.append(f'<circle cx="{a:.2f}" cy="{b:.2f}" r="3.5" fill="black"/>')
        ty = b - 14 if y >= 0 else b + 22
        out.append(f'<text x="{a:.2f}" y="{ty:.2f}" font-size="11" text-anchor="middle">'
                   f"{xml_text(g.wheel.position)} ({x:+.3f}, {y:+.3f})</text>")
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
    return out


def postures_svg(robot: Robot, kin: Kinematics, results: Sequence[PostureResult]) -> str:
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
        '<defs><marker id="posture-head" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" '
        f'markerHeight="7" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" '
        f'fill="{BLUE}"/></marker></defs>',
        f'<rect width="{width}" height="{HEIGHT}" fill="white"/>',
        f'<text x="{width / 2:g}" y="18" font-size="14" text-anchor="middle">'
        f"{xml_text(robot.name)}: wheel contacts at {len(results)} posture"
        f"{'s' if len(results) != 1 else ''} (top view of {xml_text(robot.urdf.base_link)}, "
        "one scale)</text>",
        f'<text x="{width / 2:g}" y="34" font-size="11" text-anchor="middle" fill="{GREY}">'
        "blue: a positive joint rate drives this way"
        + ("; orange: contact roller axis" if kin.drive == "mecanum" else "") + "</text>",
    ]
    return "\n".join([*head, *items, "</svg>"]) + "\n"
