"""What the templates see of the posture kinematics (wheels.kinematics: posture): the
CasADi-generated functions, the nominal posture and conditioning guard, the GoogleTest
vectors (computed here in CasADi, checked there against the compiled C) and the README's
table of the geometry at each named posture.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

import numpy as np

from generator.base.literals import cpp_double, human
from generator.kinematics import casadi_code
from generator.kinematics.derive import Kinematics
from generator.kinematics.posture import (
    Evaluated,
    PostureModel,
    posture_targets,
    random_postures,
)
from generator.model import drives
from generator.model.robot import Robot
from generator.render.kinematics_view import FunctionView, function_view

VECTOR_SEED = 7
RANDOM_VECTORS = 6


@dataclass(frozen=True)
class PostureVectorView:
    label: str
    q: tuple[str, ...]
    twist: tuple[str, str, str]
    rates: tuple[str, ...]  # J(q) twist
    fk_rates: tuple[str, ...]  # wheel rates given to the FK
    fk_twist: tuple[str, str, str]  # F(q) fk_rates
    conditioning: str
    contacts: tuple[tuple[str, str, str], ...]  # per wheel, base_link


@dataclass(frozen=True)
class PostureRowView:
    """One named posture of the README's table."""

    label: str
    lx: str
    ly: str
    yaw: str  # |J| of the yaw column (rad/s per rad/s)
    conditioning: str


@dataclass(frozen=True)
class PostureKinematicsView:
    casadi_version: str
    helpers: tuple[str, ...]
    functions: tuple[FunctionView, ...]
    chain_joints: tuple[str, ...]
    nominal: tuple[str, ...]
    nominal_conditioning: str
    guard: str
    threshold: str  # [rad or m] C++ literal
    threshold_text: str  # for people
    sensitivity: str  # for people
    threshold_error: str  # the J error the threshold allows, for people
    radius: str
    vectors: tuple[PostureVectorView, ...]
    core_labels: tuple[str, ...]  # vectors the Core-level tests drive at: targets, a random one
    ill_q: tuple[str, ...] | None  # a posture within the limits where J is refused, if any
    table: tuple[PostureRowView, ...]
    proof: str  # one line for the README
    closed_form: tuple[tuple[str, ...], ...]  # the fixed closed form IK, n x 3
    closed_form_bound: tuple[tuple[str, ...], ...]  # |J(q_nominal) - closed form| allowed


def _functions(model: PostureModel) -> tuple[tuple[str, ...], tuple[FunctionView, ...]]:
    helpers: list[str] = []
    out = []
    texts = {"wheel_kinematics": ("q[kNumJoints], radius",
                                  "ik[kNumWheels x 3], fk[3 x kNumWheels], conditioning"),
             "contact_points": ("q[kNumJoints], radius", "contacts[3 x kNumWheels]")}
    for name, (ins, outs) in texts.items():
        out.append(function_view(model.function(name), ins, outs, helpers))
    return tuple(helpers), tuple(out)


def _lit(x: float) -> str:
    """12 significant digits: the last bits of a CasADi evaluation may differ between
    machines, the generated files must not (the tests compare within 1e-9)."""
    return cpp_double(float(f"{x:.12g}"))


def _vector(label: str, ev: Evaluated, twist: tuple[float, float, float]) -> PostureVectorView:
    rates = ev.ik @ np.asarray(twist)
    n = ev.ik.shape[0]
    fk_rates = np.asarray([(-1.0) ** i * (1.0 + 0.25 * i) for i in range(n)])
    fk_twist = ev.fk @ fk_rates
    return PostureVectorView(
        label, tuple(cpp_double(x) for x in ev.q),
        (cpp_double(twist[0]), cpp_double(twist[1]), cpp_double(twist[2])),
        tuple(_lit(float(x)) for x in rates), tuple(cpp_double(float(x)) for x in fk_rates),
        (_lit(float(fk_twist[0])), _lit(float(fk_twist[1])), _lit(float(fk_twist[2]))),
        _lit(ev.conditioning),
        tuple((_lit(float(c[0])), _lit(float(c[1])), _lit(float(c[2]))) for c in ev.contacts.T))


def _named(robot: Robot) -> list[tuple[str, dict[str, float]]]:
    """(label, posture) of the nominal posture and every posture target and waypoint."""
    return [("nominal", dict(robot.nominal_posture)),
            *((t.label, t.joints) for t in posture_targets(robot))]


def posture_kinematics_view(robot: Robot, kin: Kinematics) -> PostureKinematicsView | None:
    model = kin.posture
    if model is None:
        return None
    helpers, functions = _functions(model)
    rng = random.Random(VECTOR_SEED)
    lim = robot.wheels.twist_limits
    lateral = 1.0 if drives.DRIVES[model.drive].holonomic else 0.0
    vectors = []
    table = []
    for label, posture in _named(robot):
        ev = model.evaluate(posture)
        vectors.append(_vector(label, ev, (0.8 * lim.x, 0.6 * lim.y * lateral, 0.7 * lim.z)))
        lx, ly = ev.arms()
        table.append(PostureRowView(label, human(lx), human(ly),
                                    human(float(np.mean(np.abs(ev.ik[:, 2])))),
                                    human(ev.conditioning)))
    accepted = 0
    for posture in random_postures(robot, 50, VECTOR_SEED):
        if accepted == RANDOM_VECTORS:
            break
        ev = model.evaluate({j: round(q, 9) for j, q in posture.items()})
        if model.ill_conditioned(ev.conditioning):
            continue
        accepted += 1
        twist = (round(rng.uniform(-lim.x, lim.x), 6), round(rng.uniform(-lim.y, lim.y), 6)
                 * lateral, round(rng.uniform(-lim.z, lim.z), 6))
        vectors.append(_vector(f"random_{accepted}", ev, twist))
    proof = kin.proof  # its measured errors are float noise: the README states the bound
    proof_text = "" if proof is None else (
        f"{proof.postures} postures (the posture targets and random ones within the URDF "
        "limits): the contact points equal Pinocchio's, the contact material points do not "
        "slip along the no-slip direction (Pinocchio's frame Jacobians) and FK J = I, each "
        "within 1e-9")
    return PostureKinematicsView(
        casadi_version=casadi_code.version(), helpers=helpers, functions=functions,
        chain_joints=model.chain_joints, nominal=tuple(cpp_double(x) for x in model.nominal),
        nominal_conditioning=_lit(model.nominal_conditioning),
        guard=_lit(model.guard), threshold=cpp_double(model.threshold),
        threshold_text=human(model.threshold), sensitivity=human(model.sensitivity),
        threshold_error=f"{100 * model.sensitivity * model.threshold:.2g} %",
        radius=cpp_double(model.radius),
        vectors=tuple(vectors), core_labels=_core_labels(vectors),
        ill_q=_ill_posture(robot, model), table=tuple(table), proof=proof_text,
        closed_form=tuple(tuple(cpp_double(x) for x in row) for row in kin.ik),
        closed_form_bound=tuple(tuple(_lit(x) for x in row) for row in kin.bound))


CORNER_JOINTS = 10  # up to 2^10 corners of the joint limits are searched


def _ill_posture(robot: Robot, model: PostureModel) -> tuple[str, ...] | None:
    """A posture within the URDF limits where J(q) is refused (for the test of what the
    core does there): the corners of the limits of the joints that move the wheels, then
    random postures. None when the robot has none (the guard is then tested on non-finite
    values only)."""
    limits = []
    for name in model.chain_joints:
        lim = robot.facts.joints[name].limits
        if lim is None or lim.lower is None or lim.upper is None:
            return None
        limits.append((name, lim.lower, lim.upper))
    candidates: list[dict[str, float]] = []
    if len(limits) <= CORNER_JOINTS:
        for bits in range(2 ** len(limits)):
            candidates.append({n: (hi if bits >> k & 1 else lo)
                               for k, (n, lo, hi) in enumerate(limits)})
    candidates += [{j: round(q, 9) for j, q in p.items()}
                   for p in random_postures(robot, 200, VECTOR_SEED + 1)]
    for posture in candidates:
        ev = model.evaluate(posture)
        if model.ill_conditioned(ev.conditioning) and np.all(np.isfinite(ev.ik)):
            return tuple(cpp_double(x) for x in ev.q)
    return None


def _core_labels(vectors: list[PostureVectorView]) -> tuple[str, ...]:
    """The first and last posture target and the first random posture."""
    named = [v.label for v in vectors if v.label != "nominal" and not v.label.startswith(
        "random_")]
    randoms = [v.label for v in vectors if v.label.startswith("random_")]
    labels = [*named[:1], *named[-1:], *randoms[:1]]
    return tuple(dict.fromkeys(labels)) or ("nominal",)
