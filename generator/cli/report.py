"""Human- and machine-readable reports of a robot's kinematics (`mulinex-gen kinematics`)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from generator.base.diagnostics import Diagnostic
from generator.base.literals import human

if TYPE_CHECKING:  # types only: the kinematics stage imports CasADi
    from generator.kinematics.derive import Kinematics
    from generator.model.robot import Robot


def _r(x: float, digits: int = 9) -> float:
    """Rounded for display and JSON (round-trips, drops float noise such as 1e-17)."""
    value = round(x, digits)
    return 0.0 if value == 0 else value


def _vec(v: Sequence[float]) -> list[float]:
    return [_r(x) for x in v]


def kinematics_json(robot: Robot, kin: Kinematics, diagnostics: Sequence[Diagnostic]) \
        -> dict[str, Any]:
    p = kin.params
    return {
        "robot": robot.name,
        "drive": kin.drive,
        "wheels": [
            {"position": g.wheel.position, "joint": g.wheel.joint, "center": _vec(g.center),
             "contact": _vec(g.contact), "axis": _vec(g.axis), "rolling": _vec(g.rolling),
             "radius": None if g.radius is None else _r(g.radius),
             "radius_source": g.radius_source, "sign": row.sign,
             "contact_roller_axis": _vec(g.rollers.contact_axis) if g.rollers else None,
             "roller_radius": _r(g.rollers.roller_radius)
             if g.rollers and g.rollers.roller_radius is not None else None}
            for g, row in zip(kin.geometry, kin.rows, strict=True)
        ],
        "parameters": None if p is None else {
            "radius": _r(p.radius),
            "driveshaft_x": None if p.driveshaft_x is None else _r(p.driveshaft_x),
            "driveshaft_y": None if p.driveshaft_y is None else _r(p.driveshaft_y),
            "mecanum_angle": p.mecanum_angle,
            "track_width": None if p.track_width is None else _r(p.track_width),
            "sources": dict(sorted(p.sources.items())),
        },
        "ik": [_vec(row) for row in kin.ik],
        "fk": [_vec(row) for row in kin.fk],
        "physical_ik": [_vec(row) for row in kin.physical_ik],
        "checks": [{"name": c.name, "ok": c.ok, "max_abs_error": c.max_abs_error,
                    "tolerance": c.tolerance, "detail": c.detail} for c in kin.checks],
        "diagnostics": [d.to_json() for d in diagnostics],
    }


def _matrix(rows: Sequence[Sequence[float]], labels: Sequence[str], columns: Sequence[str]) \
        -> list[str]:
    width = max((len(x) for x in labels), default=0)
    head = " " * (width + 2) + "".join(f"{c:>12}" for c in columns)
    return [head] + [f"  {label:<{width}}" + "".join(f"{human(x):>12}" for x in row)
                     for label, row in zip(labels, rows, strict=True)]


def kinematics_text(robot: Robot, kin: Kinematics) -> str:
    lines = [f"{robot.name}: {kin.drive}, {len(kin.geometry)} wheels, geometry in "
             f"{robot.urdf.base_link}"]
    if kin.geometry:
        lines.append(f"  {'pos':<6}{'joint':<26}{'contact [m]':<28}{'axis':<22}"
                     f"{'radius':<10}{'sign':<6}source")
    for g, row in zip(kin.geometry, kin.rows, strict=True):
        contact = "({:+.4f}, {:+.4f}, {:+.4f})".format(*g.contact)
        axis = "({:+.2f}, {:+.2f}, {:+.2f})".format(*g.axis)
        radius = "-" if g.radius is None else f"{g.radius:.4f}"
        lines.append(f"  {row.position:<6}{g.wheel.joint:<26}{contact:<28}{axis:<22}"
                     f"{radius:<10}{row.sign:+d}    {g.radius_source}")
    p = kin.params
    if p is not None:
        values = [("radius", p.radius), ("driveshaft_x", p.driveshaft_x),
                  ("driveshaft_y", p.driveshaft_y), ("mecanum_angle", p.mecanum_angle),
                  ("track_width", p.track_width)]
        lines.append("parameters:")
        lines += [f"  {k:<14}{v:<12.6g}({p.sources.get(k, '')})" for k, v in values
                  if v is not None]
    if kin.ik:
        names = [r.position for r in kin.rows]
        lines.append("IK  wheel rate [rad/s] = J (vx, vy, wz):")
        lines += _matrix(kin.ik, names, ("vx", "vy", "wz"))
        lines.append("FK  (vx, vy, wz) = F wheel rates:")
        lines += _matrix(kin.fk, ("vx", "vy", "wz"), names)
        lines.append("checks:")
        lines += [f"  {'ok  ' if c.ok else 'FAIL'} {c.name:<40} max error {c.max_abs_error:.2e}"
                  + (f" (allowed {c.tolerance:.2g} by the tolerances)" if c.derived else
                     f" (tolerance {c.tolerance:.0e})") for c in kin.checks]
    return "\n".join(lines)


def write_text(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
