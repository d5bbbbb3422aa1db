"""What the templates see of the fixed-geometry wheel kinematics: the drive's runtime
parameters, its parameter guards, and the CasADi-generated IK/FK function of the rows
(generator/kinematics/drives.py), embedded the way the posture kinematics are.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca

from generator.base.recent import Recent
from generator.kinematics import casadi_code
from generator.kinematics.derive import Kinematics
from generator.kinematics.drives import (
    Guard,
    Sample,
    WheelRow,
    fixed_function,
    kinematics,
    rows_key,
)


@dataclass(frozen=True)
class FunctionView:
    name: str
    signature: str
    instructions: int
    inputs_text: str
    outputs_text: str
    body: str


@dataclass(frozen=True)
class DriveParamView:
    """One drive geometry member of core::Params (beside wheel_rad)."""

    member: str
    value: str  # C++ literal, this robot's value
    comment: str  # after the member, or ""


@dataclass(frozen=True)
class FixedKinematicsView:
    casadi_version: str
    helpers: tuple[str, ...]
    function: FunctionView
    arguments: tuple[str, ...]  # core::Params members, in the function's input order
    guards: tuple[Guard, ...]  # checked after wheel_rad, in order
    needs_pi: bool  # a guard uses kPi
    rows: tuple[tuple[str, str, str], ...]  # (position, joint, sign +1.0 / -1.0) per IK row
    refused: tuple[Sample, ...]  # make_config refuses each (GoogleTest)
    accepted: tuple[Sample, ...]  # and accepts these after them
    unused_in_posture: tuple[Sample, ...]  # accepted in posture mode, where J(q) is used
    refusal_test: str  # the GoogleTest's name


def function_view(function: ca.Function, inputs_text: str, outputs_text: str,
                  helpers: list[str]) -> FunctionView:
    """The emitted C++ of `function`; its helpers are appended to `helpers` (once each)."""
    e = casadi_code.emit(function)
    helpers += [h for h in e.helpers if h not in helpers]
    return FunctionView(e.name, e.signature, e.instructions, inputs_text, outputs_text, e.body)


def drive_params(kin: Kinematics, value: dict[str, str]) -> tuple[DriveParamView, ...]:
    """The drive's geometry members of core::Params with `value` by member ("" unknown)."""
    kind = kinematics(kin.drive)
    return tuple(DriveParamView(r.member, value.get(r.member, ""), r.comment)
                 for r in kind.runtime[1:])


# Views already built, by drive and drives.rows_key (the key of the fixed function they emit);
# a long run of variants keeps a bounded number.
_VIEWS: Recent[tuple[str, tuple[str, ...]], FixedKinematicsView] = Recent(16)


def fixed_kinematics_view(kin: Kinematics) -> FixedKinematicsView | None:
    """The view is a function of the drive and the rows alone (the geometry's runtime
    parameters are symbols of the function), so variants that differ only in their numbers
    share one: building and emitting the CasADi function is the view's largest cost. The key
    is drives.rows_key: every field, with -0.0 apart from 0.0 (which `==` would merge)."""
    if kin.params is None:
        return None
    rows_text = rows_key(kin.rows)
    if rows_text is None:
        return _fixed_view(kin.drive, kin.rows)
    return _VIEWS.kept((kin.drive, rows_text), lambda: _fixed_view(kin.drive, kin.rows))


def _fixed_view(drive: str, rows: Sequence[WheelRow]) -> FixedKinematicsView:
    kind = kinematics(drive)
    helpers: list[str] = []
    members = tuple(r.member for r in kind.runtime)
    function = function_view(fixed_function(kind, rows),
                             f"p[{len(members)}] = ({', '.join(members)})",
                             "ik[kNumWheels x 3], fk[3 x kNumWheels]", helpers)
    return FixedKinematicsView(
        casadi_code.version(), tuple(helpers), function,
        members, kind.guards, any("kPi" in g.condition for g in kind.guards),
        tuple((r.position, r.joint, "1.0" if r.sign > 0 else "-1.0") for r in rows),
        kind.refused, kind.accepted,
        kind.unused_in_posture, kind.refusal_test)
