"""Top view of the wheel layout as SVG: where each wheel touches the ground, which way a
positive joint rate drives it, the contact roller direction (mecanum), and the IK lengths.

Integrators look at this to spot a flipped wheel. The SVG is written directly (a handful of
lines, circles and labels): deterministic by construction, no plotting library to import.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from generator.kinematics.derive import Kinematics
from generator.kinematics.drives import roller_direction
from generator.model.robot import Robot
from generator.render.environment import xml_text

WIDTH, HEIGHT, MARGIN = 640, 560, 70
BLUE, ORANGE, GREY = "#1f77b4", "#ff7f0e", "#888888"


@dataclass
class Canvas:
    """Metres in base_link (x forward = right, y left = up) to SVG pixels, `origin` the
    pixel of base_link's origin (the middle of the picture unless given)."""

    scale: float
    items: list[str] = field(default_factory=list)
    origin: tuple[float, float] = (WIDTH / 2, HEIGHT / 2)

    def px(self, x: float, y: float) -> tuple[float, float]:
        return self.origin[0] + x * self.scale, self.origin[1] - y * self.scale

    def line(self, a: tuple[float, float], b: tuple[float, float], color: str, width: float,
             extra: str = "") -> None:
        (x1, y1), (x2, y2) = self.px(*a), self.px(*b)
        self.items.append(f'<line x1="{x1:.2f}" y1="{y1:.2f}" x2="{x2:.2f}" y2="{y2:.2f}" '
                          f'stroke="{color}" stroke-width="{width:g}"{extra}/>')

    def arrow(self, a: tuple[float, float], b: tuple[float, float], color: str) -> None:
        self.line(a, b, color, 2.0, ' marker-end="url(#head-' + color.lstrip("#") + ')"')

    def dot(self, p: tuple[float, float], radius: float, color: str = "black") -> None:
        x, y = self.px(*p)
        self.items.append(f'<circle cx="{x:.2f}" cy="{y:.2f}" r="{radius:g}" fill="{color}"/>')

    def text(self, p: tuple[float, float], text: str, size: float = 11, anchor: str = "middle",
             color: str = "black") -> None:
        x, y = self.px(*p)
        self.items.append(f'<text x="{x:.2f}" y="{y:.2f}" font-size="{size:g}" '
                          f'text-anchor="{anchor}" fill="{color}">{xml_text(text)}</text>')

    def rect(self, lx: float, ly: float) -> None:
        x, y = self.px(-lx, ly)
        self.items.append(f'<rect x="{x:.2f}" y="{y:.2f}" width="{2 * lx * self.scale:.2f}" '
                          f'height="{2 * ly * self.scale:.2f}" fill="none" stroke="{GREY}" '
                          'stroke-dasharray="4 3"/>')


def marker(color: str) -> str:
    return (f'<marker id="head-{color.lstrip("#")}" viewBox="0 0 10 10" refX="9" refY="5" '
            'markerWidth="7" markerHeight="7" orient="auto-start-reverse">'
            f'<path d="M 0 0 L 10 5 L 0 10 z" fill="{color}"/></marker>')


def wheel_layout_svg(robot: Robot, kin: Kinematics) -> str:
    rollers = bool(robot.wheels.type and robot.wheels.type.rollers)
    named = bool(robot.wheels.type and robot.wheels.type.named)  # rows: the URDF's, unsigned
    span = max((max(abs(g.contact[0]), abs(g.contact[1])) for g in kin.geometry), default=0.3)
    span = span or 0.3
    canvas = Canvas((min(WIDTH, HEIGHT) / 2 - MARGIN) / (1.5 * span))
    arm = 0.35 * span
    canvas.arrow((0.0, 0.0), (arm, 0.0), "#d62728")
    canvas.arrow((0.0, 0.0), (0.0, arm), "#2ca02c")
    canvas.text((arm * 1.08, -0.06 * span), "x", color="#d62728")
    canvas.text((-0.06 * span, arm * 1.05), "y", color="#2ca02c")
    canvas.text((0.0, -0.12 * span), robot.urdf.base_link, color=GREY)
    params = kin.params
    if params is not None and params.driveshaft_x is not None and params.driveshaft_y is not None:
        canvas.rect(params.driveshaft_x, params.driveshaft_y)
    if params is not None and params.track_width is not None:
        t = params.track_width / 2
        canvas.line((0.0, -t), (0.0, t), GREY, 1.0, ' stroke-dasharray="4 3"')
    for g, row in zip(kin.geometry, kin.rows, strict=True):
        x, y = g.contact[0], g.contact[1]
        c = None
        if row.roller is not None:  # each wheel's own (roller wheels anywhere)
            c = (float(row.roller[0]), float(row.roller[1]), 0.0)
        elif rollers and params is not None and params.mecanum_angle is not None:
            c = g.rollers.contact_axis if g.rollers else roller_direction(row, params.mecanum_angle)
        if c is not None:
            h = 0.45 * arm
            canvas.line((x - c[0] * h, y - c[1] * h), (x + c[0] * h, y + c[1] * h), ORANGE, 5.0,
                        ' stroke-linecap="round" stroke-opacity="0.8"')
        canvas.arrow((x, y), (x + g.rolling[0] * 0.8 * arm, y + g.rolling[1] * 0.8 * arm), BLUE)
        canvas.dot((x, y), 3.5)
        first = y + (0.36 if y >= 0 else -0.29) * span  # labels clear of the arrows
        canvas.text((x, first), f"{row.position}  {g.wheel.joint}", 11)
        axis = f"axis ({g.axis[0]:+.2f}, {g.axis[1]:+.2f}, {g.axis[2]:+.2f})"
        canvas.text((x, first - 0.07 * span), axis if named else
                    f"sign {'+' if row.sign > 0 else '-'}1, {axis}", 10)
    lines = _legend(robot, kin)
    head = [
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
        f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="DejaVu Sans, sans-serif">',
        f"<defs>{''.join(marker(c) for c in (BLUE, '#d62728', '#2ca02c'))}</defs>",
        f'<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>',
        f'<text x="{WIDTH / 2:g}" y="22" font-size="14" text-anchor="middle">'
        f"{xml_text(robot.name)}: {xml_text(kin.drive)} wheel layout (top view of "
        f"{xml_text(robot.urdf.base_link)})</text>",
        f'<text x="{WIDTH / 2:g}" y="40" font-size="11" text-anchor="middle" fill="{GREY}">'
        "blue: a positive joint rate drives this way"
        + ("; orange: contact roller axis" if rollers else "") + "</text>",
    ]
    legend = [f'<text x="12" y="{HEIGHT - 12 - 14 * (len(lines) - 1 - i)}" font-size="11" '
              f'font-family="DejaVu Sans Mono, monospace">{xml_text(line)}</text>'
              for i, line in enumerate(lines)]
    return "\n".join([*head, *canvas.items, *legend, "</svg>"]) + "\n"


def _legend(robot: Robot, kin: Kinematics) -> list[str]:
    p = kin.params
    if p is None:
        return []
    lines = [f"r = {p.radius:.4f} m ({p.sources.get('radius', '')})"]
    if p.driveshaft_x is not None and p.driveshaft_y is not None:
        lines += [f"lx = {p.driveshaft_x:.4f} m ({p.sources.get('driveshaft_x', '')})",
                  f"ly = {p.driveshaft_y:.4f} m ({p.sources.get('driveshaft_y', '')})",
                  f"mecanum_angle = {p.mecanum_angle:g} deg "
                  f"({p.sources.get('mecanum_angle', '')})"]
    if p.track_width is not None:
        lines.append(f"track = {p.track_width:.4f} m ({p.sources.get('track_width', '')})")
    return lines
