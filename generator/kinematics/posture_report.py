"""`mulinex-gen kinematics --posture ...`: the wheel geometry, J and its inverse evaluated at
any posture of the controller's joints, in text and JSON, for robots in either wheel mode (a
fixed-mode robot is told how far its constant geometry is from the posture's).

A posture is a list of tokens: `joint=value` [rad or m], or the name of a posture of the
description (its final targets). Joints not given are at the nominal posture.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from generator.base.errors import UsageError
from generator.base.literals import human
from generator.kinematics.derive import Kinematics, slip_directions
from generator.kinematics.posture import Evaluated, PostureModel, build, posture_targets
from generator.model.robot import Robot


@dataclass(frozen=True)
class PostureResult:
    label: str
    joints: dict[str, float]  # every controller joint's value
    ev: Evaluated
    ill_conditioned: bool
    plane_tilt_deg: float  # angle between base z and the plane through the contacts
    plane_residual: float  # [m] largest distance of a contact from that plane


@dataclass(frozen=True)
class Requested:
    """The --posture groups of one `kinematics` run, evaluated on one model."""

    model: PostureModel | None  # None when no posture was asked for
    results: tuple[PostureResult, ...]


def requested(robot: Robot, kin: Kinematics, groups: Sequence[Sequence[str]]) -> Requested:
    """--posture groups evaluated (UsageError for unknown joints or postures)."""
    if not groups:
        return Requested(None, ())
    model = model_for(robot, kin)
    return Requested(model, tuple(evaluate(model, *parse(robot, g)) for g in groups))


def json_sections(robot: Robot, kin: Kinematics, asked: Requested) -> dict[str, Any]:
    """The posture parts of `kinematics --json`: the summary of a posture-mode robot, and the
    postures asked for."""
    out: dict[str, Any] = {}
    model = kin.posture
    if model is not None:
        out["posture_kinematics"] = {
            "joints": list(model.chain_joints), "threshold": model.threshold,
            "sensitivity": model.sensitivity, "conditioning_guard": model.guard,
            "postures": [as_json(p, model) for p in summary(robot, model)]}
    if asked.model is not None:
        out["postures"] = [as_json(p, asked.model) for p in asked.results]
    return out


def text_sections(robot: Robot, kin: Kinematics, asked: Requested) -> list[str]:
    """The same for the text report."""
    out = [summary_text(robot, kin.posture)] if kin.posture is not None else []
    if asked.model is not None:
        out += [text(robot, kin, asked.model, p) for p in asked.results]
    return out


def model_for(robot: Robot, kin: Kinematics) -> PostureModel:
    """The robot's posture model (built on demand for a fixed-mode robot)."""
    if kin.posture is not None:
        return kin.posture
    if kin.params is None or not kin.geometry:
        raise UsageError(f"{robot.name} has no wheel kinematics to evaluate at a posture")
    if not robot.joints:
        raise UsageError(f"{robot.name} has no joints: its wheel geometry has no posture")
    directions = slip_directions(kin.rows, kin.geometry, kin.params, kin.drive)
    return build(robot, kin.geometry, directions, kin.params.radius,
                 [row.scale for row in kin.rows])


def parse(robot: Robot, tokens: Sequence[str]) -> tuple[str, dict[str, float]]:
    """(label, joint values) of one --posture group; UsageError on an unknown name."""
    values: dict[str, float] = {}
    names = {p.name: p for p in robot.postures}
    for token in tokens:
        joint, sep, text = token.partition("=")
        if not sep:
            if token not in names:
                raise UsageError(_unknown("posture", token, list(names)) +
                                 " (or give joint=value)")
            values.update(names[token].final(robot.joints, robot.nominal_posture))
            continue
        if joint not in robot.joints:
            raise UsageError(_unknown("joint", joint, list(robot.joints)) +
                             " (one of the description's `joints`)")
        try:
            value = float(text)
        except ValueError:
            raise UsageError(f"--posture {token}: {text!r} is not a number") from None
        if not math.isfinite(value):
            raise UsageError(f"--posture {token}: the value must be finite")
        values[joint] = value
    return " ".join(tokens), values


def _unknown(kind: str, name: str, known: list[str]) -> str:
    close = difflib.get_close_matches(name, known, n=1)
    hint = f"; did you mean {close[0]}?" if close else ""
    return f"--posture: no {kind} {name!r}{hint}"


def evaluate(model: PostureModel, label: str, values: dict[str, float]) -> PostureResult:
    ev = model.evaluate(values)
    tilt, residual = contact_plane(ev)
    return PostureResult(label, dict(zip(model.joints, ev.q, strict=True)), ev,
                         model.ill_conditioned(ev.conditioning), tilt, residual)


def contact_plane(ev: Evaluated) -> tuple[float, float]:
    """(tilt [deg] from base z, largest residual [m]) of the plane fitted to the contacts."""
    p = ev.contacts.T
    if p.shape[0] < 3 or not np.all(np.isfinite(p)):
        return 0.0, 0.0
    a = np.c_[p[:, 0], p[:, 1], np.ones(len(p))]
    coef = np.linalg.lstsq(a, p[:, 2], rcond=None)[0]
    normal = np.array([-coef[0], -coef[1], 1.0])
    tilt = math.degrees(math.acos(1.0 / float(np.linalg.norm(normal))))
    return tilt, float(np.max(np.abs(p[:, 2] - a @ coef)))


def summary(robot: Robot, model: PostureModel) -> list[PostureResult]:
    """The nominal posture and each description posture's final targets."""
    groups = [("nominal", dict(robot.nominal_posture)),
              *((t.label, t.joints) for t in posture_targets(robot) if t.final)]
    return [evaluate(model, label, values) for label, values in groups]


def summary_text(robot: Robot, model: PostureModel) -> str:
    """The posture-mode lines of the kinematics report: what J(q) follows, how often it is
    re-evaluated, the guard, and the geometry at each posture of the description."""
    lines = [f"posture kinematics (wheels.kinematics: posture): J(q) follows "
             f"{', '.join(model.chain_joints)}",
             f"  re-evaluated when a joint moved > {human(model.threshold)} (J changes by <= "
             f"{human(model.sensitivity)} of its largest entry per unit motion); refused below "
             f"conditioning {human(model.guard)}",
             f"  {'posture':<20}{'lx':>10}{'ly':>10}{'conditioning':>14}"]
    for r in summary(robot, model):
        lx, ly = r.ev.arms()
        flag = "  ILL-CONDITIONED" if r.ill_conditioned else ""
        lines.append(f"  {r.label:<20}{human(lx):>10}{human(ly):>10}"
                     f"{human(r.ev.conditioning):>14}{flag}")
    lines.append("  (`--posture NAME|JOINT=VALUE ...` evaluates any posture)")
    return "\n".join(lines)


def text(robot: Robot, kin: Kinematics, model: PostureModel, result: PostureResult) -> str:
    ev = result.ev
    lines = [f"at posture {result.label}:",
             "  joints  " + ", ".join(f"{j}={human(q)}" for j, q in result.joints.items()),
             "  wheel contacts in " + robot.urdf.base_link + " [m]:"]
    for k, g in enumerate(kin.geometry):
        x, y, z = (float(v) for v in ev.contacts[:, k])
        lines.append(f"    {g.wheel.position:<5} {g.wheel.joint:<24} "
                     f"({x:+.4f}, {y:+.4f}, {z:+.4f})")
    lx, ly = ev.arms()
    lines.append(f"  lx {human(lx)}  ly {human(ly)}  (mean |x|, |y| of the contacts)")
    lines.append(f"  contact plane tilted {result.plane_tilt_deg:.2f} deg from "
                 f"{robot.urdf.base_link} z (contacts {1000 * result.plane_residual:.1f} mm off "
                 "one plane); J assumes a level base")
    verdict = "ILL-CONDITIONED: the controller stops the wheels here" if result.ill_conditioned \
        else "ok"
    lines.append(f"  conditioning {human(ev.conditioning)} (guard {human(model.guard)}): {verdict}")
    lines.append("  IK  wheel rate [rad/s] = J (vx, vy, wz):")
    for k, g in enumerate(kin.geometry):
        lines.append(f"    {g.wheel.position:<5}" + "".join(f"{human(float(v)):>12}"
                                                         for v in ev.ik[k]))
    if robot.wheels.kinematics == "fixed" and kin.ik:
        fixed = np.asarray(kin.ik)
        col = float(np.max(np.abs(fixed[:, 2] - ev.ik[:, 2]))) / max(
            float(np.max(np.abs(ev.ik[:, 2]))), 1e-12)
        lines.append(f"  wheels.kinematics is fixed: its constant yaw column is {100 * col:.1f} % "
                     "off at this posture (posture mode follows the legs)")
    return "\n".join(lines)


def as_json(result: PostureResult, model: PostureModel) -> dict[str, Any]:
    ev = result.ev
    lx, ly = ev.arms()

    def mat(m: np.ndarray) -> list[list[float]]:
        return [[round(float(x), 12) + 0.0 for x in row] for row in m]
    return {"label": result.label, "joints": result.joints, "contacts": mat(ev.contacts.T),
            "axes": mat(ev.axes.T), "lx": round(lx, 12), "ly": round(ly, 12),
            "ik": mat(ev.ik), "fk": mat(ev.fk), "conditioning": round(ev.conditioning, 12),
            "conditioning_guard": model.guard, "ill_conditioned": result.ill_conditioned,
            "contact_plane_tilt_deg": round(result.plane_tilt_deg, 9),
            "contact_plane_residual": round(result.plane_residual, 12)}
