"""Wheel kinematics that follow the legs: the no-slip Jacobian J(q) of wheels on actuated
chains, as CasADi SX expressions of the controller's joint positions q (and the wheel radius
r, a tunable parameter), its least-squares inverse and a conditioning measure.

For each wheel, from its symbolic chain (generator.kinematics.chains): the circle centre C(q)
and spin axis a(q) (the wheel's own frame, measured at the nominal posture by
generator.kinematics.wheel_geometry),
the ground normal z of a level base, the contact point p = C - r up with up = z made
perpendicular to a, the rolling direction d = a x up and — mecanum — the contact roller axis
c = alpha a + beta d, (alpha, beta) the IK's roller angle relative to the wheel (constant as
the leg moves: the wheel turns under its rollers). The rows are generator.kinematics.wheel_physics'
no-slip rates at p, d, c: exactly the physics the fixed-geometry checks use, so J(q_nominal)
equals the fixed closed form at the URDF's lx, ly.

FK: (J^T J)^-1 J^T on the drive's observable columns (vx, vy, wz mecanum; vx, wz
differential), the normal matrix N = J^T J inverted in closed form (adjugate / determinant).
Conditioning: det N(q, r) / prod diag N(q_nominal, r), the Gram determinant of J's columns
measured in the nominal posture's column lengths: 1 for orthogonal columns as long as the
nominal ones, falling with the square of a column that shrinks (a yaw arm going to 0) and
0 when a column becomes a combination of the others (wheels in a line); independent of
units and of the radius. The guard is a fraction (ILL_CONDITIONED) of its nominal value.
"""

from __future__ import annotations

import dataclasses
import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np

from generator.kinematics.chains import ChainBuilder, ChainError, Pose, unit_up
from generator.kinematics.drives import least_squares
from generator.kinematics.wheel_geometry import SlipProbe, WheelGeometry
from generator.kinematics.wheel_physics import no_slip_rate
from generator.model import drives
from generator.model.robot import Robot
from generator.source.load import PathKey

# Conditioning below this fraction of the nominal one stops the wheels: a column (a yaw arm)
# shrunk to 10 % of its nominal length, or columns that are nearly dependent (wheels close to a
# line). Above it the IK stays exact; only the odometry's noise grows, by 1/sigma.
ILL_CONDITIONED = 0.01
# J is re-evaluated when a joint moved by more than the threshold since the last evaluation;
# the threshold is chosen per robot so that the J error it allows stays below this fraction of
# J's largest entry (first order, all joints moving at once; measured at SENSITIVITY_POSTURES).
THRESHOLD_ERROR = 1e-3
SENSITIVITY_POSTURES = 100
SENSITIVITY_SEED = 17


@dataclass(frozen=True)
class WheelFrame:
    """What a wheel is in its own joint frame (constant as the legs move)."""

    joint: str
    center: tuple[float, float, float]
    axis: tuple[float, float, float]
    roller: tuple[float, float] | None  # (alpha, beta): c = alpha a + beta d, mecanum
    scale: float = 1.0  # its radius / r (the runtime wheel_rad scales every wheel)


@dataclass(frozen=True)
class PostureModel:
    """The symbolic posture kinematics of one robot."""

    drive: str
    joints: tuple[str, ...]  # the controller's joints (core order): the entries of q
    chain_joints: tuple[str, ...]  # the ones that move a wheel (q's other entries are unused)
    held: tuple[tuple[str, str], ...]  # (wheel joint, movable chain joint not in joints)
    frames: tuple[WheelFrame, ...]
    q: ca.SX  # len(joints) x 1
    r: ca.SX  # 1 x 1
    ik: ca.SX  # n x 3
    fk: ca.SX  # 3 x n
    conditioning: ca.SX  # 1 x 1, det N(q) / prod diag N(q_nominal)
    contacts: ca.SX  # 3 x n, base_link
    axes: ca.SX  # 3 x n
    slip_directions: ca.SX  # 3 x n: c (mecanum) or d (differential)
    nominal: tuple[float, ...]  # q at the nominal posture
    radius: float
    nominal_conditioning: float
    sensitivity: float = 0.0  # max over postures of sum_k |dJ/dq_k| / max|J| [1/rad or 1/m]
    threshold: float = 0.0  # [rad or m] re-evaluate J when a joint moved by more than this

    def function(self, name: str) -> ca.Function:
        """The CasADi function `name` of (q, r): what generator.kinematics.casadi_code emits."""
        outputs = {"wheel_kinematics": [self.ik, self.fk, self.conditioning],
                   "contact_points": [self.contacts]}[name]
        return ca.Function(name, [self.q, self.r], [ca.densify(o) for o in outputs])

    def posture_vector(self, posture: Mapping[str, float]) -> list[float]:
        """q for `posture` (joints not given are at the nominal posture)."""
        return [float(posture.get(j, n)) for j, n in zip(self.joints, self.nominal, strict=True)]

    @cached_property
    def _numeric(self) -> ca.Function:
        """Everything evaluate() returns, as one CasADi function (built once per model)."""
        return ca.Function("posture", [self.q, self.r], [
            ca.densify(o) for o in (self.ik, self.fk, self.conditioning, self.contacts,
                                    self.axes, self.slip_directions)])

    def evaluate(self, posture: Mapping[str, float], radius: float | None = None) -> Evaluated:
        q = self.posture_vector(posture)
        r = self.radius if radius is None else radius
        ik, fk, cond, contacts, axes, slips = self._numeric(q, r)
        return Evaluated(tuple(q), np.asarray(ik), np.asarray(fk), float(cond),
                         np.asarray(contacts), np.asarray(axes), np.asarray(slips))

    def ill_conditioned(self, conditioning: float) -> bool:
        return not conditioning >= ILL_CONDITIONED * self.nominal_conditioning

    @property
    def guard(self) -> float:
        """The conditioning below which the controller stops the wheels."""
        return ILL_CONDITIONED * self.nominal_conditioning


@dataclass(frozen=True)
class Evaluated:
    q: tuple[float, ...]
    ik: np.ndarray  # n x 3
    fk: np.ndarray  # 3 x n
    conditioning: float
    contacts: np.ndarray  # 3 x n
    axes: np.ndarray  # 3 x n
    slip_directions: np.ndarray  # 3 x n

    def arms(self) -> tuple[float, float]:
        """(lx, ly): the mean |x| and |y| of the contact points."""
        return (float(np.mean(np.abs(self.contacts[0]))),
                float(np.mean(np.abs(self.contacts[1]))))


@dataclass(frozen=True)
class PostureTarget:
    """One waypoint or final target of a description posture; each segment starts where the
    previous one ended, the first at the nominal posture."""

    label: str  # the posture's name, or <name>_waypoint_<k>
    path: PathKey  # its `joints` key in the description
    final: bool
    joints: dict[str, float]


def posture_targets(robot: Robot) -> list[PostureTarget]:
    """Every waypoint and final target of every posture, in description order."""
    out = []
    for posture in robot.postures:
        current = dict(robot.nominal_posture)
        last = len(posture.segments) - 1
        for index, segment in enumerate(posture.segments):
            current = {**current, **segment.targets}
            final = index == last
            out.append(PostureTarget(
                posture.name if final else f"{posture.name}_waypoint_{index + 1}",
                ("postures", posture.name, "joints") if final else
                ("postures", posture.name, "waypoints", index, "joints"), final, dict(current)))
    return out


def _roller(direction: Sequence[float], axis: Sequence[float], rolling: Sequence[float]) \
        -> tuple[float, float]:
    """(alpha, beta) of the roller axis alpha a + beta d in the wheel's (axis, rolling) plane
    whose ground projection is `direction` (a ground-plane roller direction). The axis may
    leave the ground plane (a tilted wheel at the nominal posture): only its ground part
    (orthogonal to the rolling direction) carries alpha, so dividing by its squared length
    recovers the roller's own alpha, not alpha cos^2(tilt)."""
    c = np.asarray(direction, dtype=float)
    ground_axis = np.array([axis[0], axis[1], 0.0])
    ground_rolling = np.array([rolling[0], rolling[1], 0.0])
    alpha = float(c @ ground_axis) / float(ground_axis @ ground_axis)
    beta = float(c @ ground_rolling) / float(ground_rolling @ ground_rolling)
    norm = math.hypot(alpha, beta)
    return round(alpha / norm, 12) + 0.0, round(beta / norm, 12) + 0.0


def _local(pose: Pose, q: ca.SX, q0: Sequence[float],
           g: WheelGeometry) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """The wheel centre and axis of `g` (base_link, nominal posture) in the frame `pose` of
    its joint."""
    f = ca.Function("pose", [q], [pose.rotation, pose.translation])
    rot, trans = (np.asarray(v, dtype=float) for v in f(np.asarray(q0, dtype=float)))
    center = rot.T @ (np.asarray(g.center) - trans.reshape(3))
    axis = rot.T @ np.asarray(g.axis)

    def clean(v: np.ndarray) -> tuple[float, float, float]:
        out = [round(float(x), 12) + 0.0 for x in v]
        return (out[0], out[1], out[2])
    return clean(center), clean(axis)


def build(robot: Robot, geometry: Sequence[WheelGeometry], directions: Sequence[Any],
          radius: float, scales: Sequence[float] | None = None) -> PostureModel:
    """The posture kinematics of `robot`, its wheels measured at the nominal posture as
    `geometry`, the IK's slip `directions` there (generator.kinematics.derive) and `radius`;
    `scales`: each wheel's radius over `radius` (its IK row's, 1 for all when not given)."""
    drive = robot.wheels.drive
    kind = drives.DRIVES[drive]
    joints = tuple(robot.joints)
    q = ca.SX.sym("q", len(joints))
    r = ca.SX.sym("r")
    nominal_posture = robot.nominal_posture
    nominal = tuple(float(nominal_posture.get(j, 0.0)) for j in joints)
    base = robot.urdf.base_link
    builder = ChainBuilder(robot.facts.kinematic_xml(base), base, nominal_posture,
                           {j: q[i] for i, j in enumerate(joints)})
    frames: list[WheelFrame] = []
    rows, contacts, axes, slips = [], [], [], []
    twist = [ca.SX.sym(n) for n in ("vx", "vy", "wz")]
    moving: set[str] = set()
    held: list[tuple[str, str]] = []
    for g, direction, scale in zip(geometry, directions, scales or [1.0] * len(geometry),
                                   strict=True):
        joint = g.wheel.joint
        chain = builder.chain_joints(joint)
        moving.update(j for j in chain if j in joints)
        held += [(joint, j) for j in chain if j not in joints]
        pose = builder.joint_frame(joint)
        center, axis = _local(pose, q, nominal, g)
        roller = _roller(direction, g.axis, g.rolling) if kind.rollers else None
        frames.append(WheelFrame(joint, center, axis, roller, scale))
        own = r if scale == 1.0 else r * scale  # this wheel's radius
        a = pose.direction(axis)
        up = unit_up(a)
        p = pose.point(center) - own * up
        d = ca.cross(a, up)
        c = roller[0] * a + roller[1] * d if roller is not None else d
        rate = no_slip_rate(p[0], p[1], own, [d[0], d[1]],
                            [c[0], c[1]] if roller is not None else None, twist)
        rows.append(ca.jacobian(rate, ca.vertcat(*twist)))
        contacts.append(p)
        axes.append(a)
        slips.append(c)
    ik = ca.vertcat(*rows)
    fk, cond = _least_squares(ik, kind.columns, q, nominal)
    model = PostureModel(drive, joints, tuple(j for j in joints if j in moving), tuple(held),
                         tuple(frames),
                         q, r, ik, fk, cond, ca.horzcat(*contacts), ca.horzcat(*axes),
                         ca.horzcat(*slips), nominal, radius, 0.0)
    nominal_cond = float(ca.Function("c", [q, r], [cond])(nominal, radius))
    s = _sensitivity(model, random_postures(robot, SENSITIVITY_POSTURES, SENSITIVITY_SEED))
    return dataclasses.replace(model, nominal_conditioning=round(nominal_cond, 12),
                               sensitivity=s, threshold=_threshold(s))


def _sensitivity(model: PostureModel, postures: Sequence[Mapping[str, float]]) -> float:
    """The largest first-order change of J, relative to its largest entry, per unit motion of
    every joint at once: max over postures and entries of sum_k |dJ_ij / dq_k| / max|J|."""
    dj = ca.Function("dj", [model.q, model.r], [ca.jacobian(ca.vec(model.ik), model.q),
                                                  model.ik])
    worst = 0.0
    for posture in postures:
        d, ik = (np.asarray(v, dtype=float) for v in dj(model.posture_vector(posture),
                                                        model.radius))
        scale = float(np.max(np.abs(ik)))
        if np.all(np.isfinite(d)) and np.isfinite(scale) and scale > 0.0:
            worst = max(worst, float(np.max(np.sum(np.abs(d), axis=1))) / scale)
    return float(f"{worst:.3g}")


def _threshold(sensitivity: float) -> float:
    """THRESHOLD_ERROR / sensitivity rounded down to 1, 2 or 5 times a power of ten."""
    if sensitivity <= 0.0:
        return 1e-3
    limit = THRESHOLD_ERROR / sensitivity
    exponent = math.floor(math.log10(limit))
    for step in (5.0, 2.0, 1.0):
        if step * 10.0 ** exponent <= limit:
            return float(f"{step * 10.0 ** exponent:.1g}")
    return float(f"{10.0 ** exponent:.1g}")

def _least_squares(ik: ca.SX, columns: Sequence[int], q: ca.SX,
                   nominal: Sequence[float]) -> tuple[ca.SX, ca.SX]:
    """(FK 3 x n, conditioning): the pseudo-inverse on `columns` (the others' rows are 0)."""
    fk, n, det = least_squares(ik, columns)
    n_nominal = ca.substitute(n, q, ca.SX(np.asarray(nominal, dtype=float).reshape(-1, 1)))
    diagonal = ca.SX(1.0)
    for k in range(n.shape[0]):
        diagonal = diagonal * n_nominal[k, k]
    return fk, det / ca.fmax(diagonal, 1e-300)  # a zero column: 0, not 0/0


# --------------------------------------------------------------------------- proof


@dataclass(frozen=True)
class Proof:
    postures: int  # random postures checked (plus rest/stand/nominal)
    skipped: int  # random postures with a vertical wheel axis (no ground contact defined)
    contact_error: float  # [m] CasADi contact points vs Pinocchio's placements
    slip_error: float  # [m/s] per unit twist, Pinocchio's frame Jacobians
    fk_error: float  # |FK J - I| on the observable columns


def random_postures(robot: Robot, n: int, seed: int) -> list[dict[str, float]]:
    """`n` postures of the controller's joints, uniform within the URDF limits."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        posture = {}
        for name in robot.joints:
            lim = robot.facts.joints[name].limits
            lo = lim.lower if lim is not None and lim.lower is not None else -math.pi
            hi = lim.upper if lim is not None and lim.upper is not None else math.pi
            posture[name] = rng.uniform(lo, hi)
        out.append(posture)
    return out


def prove(robot: Robot, model: PostureModel, postures: Sequence[Mapping[str, float]]) -> Proof:
    """J(q) from the expressions against Pinocchio at each posture: the contact points and
    axes from Pinocchio's own forward kinematics, and the velocity of the contact material
    point along the no-slip direction for J's rates (frame Jacobians of a free-flyer model),
    for the three unit twists. Returns the worst errors."""
    worst = [0.0, 0.0, 0.0]
    skipped = 0
    with SlipProbe(robot, [f.joint for f in model.frames]) as probe:
        for posture in postures:
            ev = _evaluate_safe(model, posture)
            if ev is None:
                skipped += 1
                continue
            at = {**posture, **dict(zip(model.joints, ev.q, strict=True))}
            errs = _prove_one(probe, model, ev, at)
            worst = [max(a, b) for a, b in zip(worst, errs, strict=True)]
    return Proof(len(postures) - skipped, skipped, *worst)


def _evaluate_safe(model: PostureModel, posture: Mapping[str, float]) -> Evaluated | None:
    ev = model.evaluate(posture)
    if not (np.all(np.isfinite(ev.ik)) and np.all(np.isfinite(ev.contacts))):
        return None
    if np.any(np.abs(ev.axes[2]) > 0.99):  # an (almost) vertical wheel: no ground contact
        return None
    return ev


def _prove_one(probe: SlipProbe, model: PostureModel, ev: Evaluated,
               posture: Mapping[str, float]) -> tuple[float, float, float]:
    state = probe.at(posture)
    contacts = []
    contact_err = 0.0
    for k, (wheel, frame) in enumerate(zip(probe.wheel_frames(state), model.frames,
                                           strict=True)):
        centre = wheel.act(np.asarray(frame.center))  # Pinocchio's, not the expressions'
        axis = wheel.rotation @ np.asarray(frame.axis)
        up = np.array([0.0, 0.0, 1.0]) - axis[2] * axis
        contact = centre - model.radius * frame.scale * up / np.linalg.norm(up)
        contact_err = max(contact_err, float(np.max(np.abs(contact - ev.contacts[:, k]))),
                          float(np.max(np.abs(axis - ev.axes[:, k]))))
        contacts.append(contact)
    motions = [(tuple(np.eye(3)[i]), list(ev.ik @ np.eye(3)[i])) for i in range(3)]
    slip = probe.errors(state, contacts, list(ev.slip_directions.T), motions)
    cols = list(drives.DRIVES[model.drive].columns)
    fk_err = float(np.max(np.abs((ev.fk @ ev.ik)[np.ix_(cols, cols)] - np.eye(len(cols)))))
    return contact_err, max(abs(e) for e in slip), fk_err


__all__ = [
    "ILL_CONDITIONED",
    "ChainError",
    "PostureModel",
    "Proof",
    "build",
    "prove",
    "random_postures",
]
