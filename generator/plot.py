"""Top view of the wheel layout as SVG: where each wheel touches the ground, which way a
positive joint rate drives it, the contact roller direction (mecanum), and the IK lengths.

Integrators look at this to spot a flipped wheel. The SVG is deterministic (fixed hash
salt, no date metadata, text kept as text) so it can be committed and diffed.
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from generator.kinematics import Kinematics, roller_direction
from generator.model import Robot


def wheel_layout_svg(robot: Robot, kin: Kinematics) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rc: dict[str, Any] = {"svg.hashsalt": "mulinex-gen", "svg.fonttype": "none", "font.size": 8,
          "font.family": "DejaVu Sans", "axes.unicode_minus": False}
    with plt.rc_context(rc):  # type: ignore[arg-type]
        fig, ax = plt.subplots(figsize=(6.4, 5.6))
        _draw(ax, robot, kin)
        buffer = io.StringIO()
        fig.savefig(buffer, format="svg", metadata={"Date": None, "Creator": "mulinex-gen"})
        plt.close(fig)
    return buffer.getvalue()


def _draw(ax: object, robot: Robot, kin: Kinematics) -> None:
    from matplotlib.axes import Axes

    assert isinstance(ax, Axes)
    points = np.array([g.contact[:2] for g in kin.geometry]) if kin.geometry else np.zeros((1, 2))
    span = float(np.max(np.abs(points))) if points.size else 0.3
    arrow = 0.35 * span
    ax.set_aspect("equal")
    # Base frame axes (x forward, y left): drawn with x to the right.
    ax.annotate("", (arrow, 0), (0, 0), arrowprops={"arrowstyle": "->", "color": "red"})
    ax.annotate("", (0, arrow), (0, 0), arrowprops={"arrowstyle": "->", "color": "green"})
    ax.text(arrow, -0.04 * span, "x", color="red", ha="center", va="top")
    ax.text(-0.04 * span, arrow, "y", color="green", ha="right", va="center")
    ax.text(0, -0.08 * span, robot.urdf.base_link, ha="center", va="top", color="dimgray")
    params = kin.params
    for g, row in zip(kin.geometry, kin.rows, strict=True):
        x, y = g.contact[0], g.contact[1]
        ax.plot([x], [y], "o", color="black", markersize=4)
        d = np.array(g.rolling[:2]) * arrow * 0.8
        ax.annotate("", (x + d[0], y + d[1]), (x, y),
                    arrowprops={"arrowstyle": "-|>", "color": "tab:blue", "lw": 1.5})
        if kin.drive == "mecanum" and params is not None and params.mecanum_angle is not None:
            c = g.rollers.contact_axis if g.rollers else roller_direction(row, params.mecanum_angle)
            cv = np.array(c[:2]) * arrow * 0.45
            ax.plot([x - cv[0], x + cv[0]], [y - cv[1], y + cv[1]], "-", color="tab:orange",
                    lw=3, alpha=0.8, solid_capstyle="round")
        sign = "+" if row.sign > 0 else "-"
        label_y = y + (0.18 if y >= 0 else -0.18) * span
        ax.text(x, label_y, f"{row.position}  {g.wheel.joint}\nsign {sign}1  axis "
                f"({g.axis[0]:+.2f}, {g.axis[1]:+.2f}, {g.axis[2]:+.2f})",
                ha="center", va="center", fontsize=7)
    _dimensions(ax, kin, span)
    ax.set_xlim(-1.6 * span, 1.6 * span)
    ax.set_ylim(-1.6 * span, 1.6 * span)
    ax.set_xlabel(f"x [m] ({robot.urdf.base_link}, top view)")
    ax.set_ylabel("y [m]")
    title = f"{robot.name}: {kin.drive} wheel layout"
    ax.set_title(title + "\nblue: positive joint rate drives this way; orange: contact roller axis"
                 if kin.drive == "mecanum" else title + "\nblue: positive joint rate drives "
                 "this way", fontsize=8)
    ax.grid(True, lw=0.3)


def _dimensions(ax: object, kin: Kinematics, span: float) -> None:
    from matplotlib.axes import Axes

    assert isinstance(ax, Axes)
    p = kin.params
    if p is None:
        return
    lines = [f"r = {p.radius:.4f} m ({p.sources.get('radius', '')})"]
    if p.driveshaft_x is not None and p.driveshaft_y is not None:
        lx, ly = p.driveshaft_x, p.driveshaft_y
        ax.plot([-lx, lx, lx, -lx, -lx], [-ly, -ly, ly, ly, -ly], ":", color="gray", lw=0.8)
        lines += [f"lx = {lx:.4f} m ({p.sources.get('driveshaft_x', '')})",
                  f"ly = {ly:.4f} m ({p.sources.get('driveshaft_y', '')})",
                  f"mecanum_angle = {p.mecanum_angle:g} deg ({p.sources.get('mecanum_angle', '')})"]
    if p.track_width is not None:
        t = p.track_width
        ax.plot([0, 0], [-t / 2, t / 2], "--", color="gray", lw=0.8)
        lines.append(f"track = {t:.4f} m ({p.sources.get('track_width', '')})")
    ax.text(-1.55 * span, -1.55 * span, "\n".join(lines), ha="left", va="bottom", fontsize=7,
            family="monospace")
