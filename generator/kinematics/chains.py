"""Symbolic kinematic chains: the placement of a wheel joint frame in base_link as CasADi SX
expressions of the robot's joint positions, built from the Pinocchio model.

Pinocchio's Python wheel has no CasADi bindings, so the chain is rebuilt here from what the
model holds: each joint's placement in its parent joint frame and its motion subspace (the
axis of a revolute, continuous or prismatic joint). Fixed joints are already folded into the
placements. Joints listed in `symbols` become SX variables; every other joint on the chain is
a constant at its posture value (a passive or unmeasured joint), so the expressions depend on
exactly the joints the controller measures.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from generator.base.errors import MulinexError
from generator.source.urdf import pinocchio_model


class ChainError(MulinexError):
    """A joint on a wheel chain that the symbolic model cannot represent."""


@dataclass(frozen=True)
class Pose:
    """A placement in base_link: rotation (3x3) and translation (3x1), SX."""

    rotation: ca.SX
    translation: ca.SX

    def point(self, local: Any) -> ca.SX:
        return self.rotation @ ca.SX(np.asarray(local, dtype=float).reshape(3, 1)) + \
            self.translation

    def direction(self, local: Any) -> ca.SX:
        return self.rotation @ ca.SX(np.asarray(local, dtype=float).reshape(3, 1))


def _identity() -> Pose:
    return Pose(ca.SX.eye(3), ca.SX.zeros(3, 1))


def _rotation(axis: np.ndarray, angle: Any) -> ca.SX:
    """Rodrigues' formula; exact zeros of an axis-aligned axis stay structural zeros."""
    x, y, z = (float(a) for a in axis)
    c, s = ca.cos(angle), ca.sin(angle)
    v = 1 - c
    rotation: ca.SX = ca.vertcat(
        ca.horzcat(c + x * x * v, x * y * v - z * s, x * z * v + y * s),
        ca.horzcat(y * x * v + z * s, c + y * y * v, y * z * v - x * s),
        ca.horzcat(z * x * v - y * s, z * y * v + x * s, c + z * z * v))
    return rotation


def _clean(a: np.ndarray) -> np.ndarray:
    """Exact 0 and +-1 where Pinocchio's placements carry 1e-17 noise: fewer operations in
    the generated code, the same values to far below any tolerance."""
    out = np.where(np.abs(a) < 1e-15, 0.0, a)
    return np.where(np.abs(np.abs(out) - 1.0) < 1e-15, np.sign(out), out)


def _motion(model: Any, data: Any, jid: int) -> tuple[str, np.ndarray]:
    """('revolute' | 'prismatic', unit axis in the joint frame) of a one-DoF joint."""
    import pinocchio as pin

    jmodel = model.joints[jid]
    if jmodel.nv != 1:
        raise ChainError(f"joint {model.names[jid]} has {jmodel.nv} degrees of freedom")
    if "Mimic" in jmodel.shortname():
        raise ChainError(f"joint {model.names[jid]} is a mimic joint")
    s = np.asarray(data.joints[jid].S).reshape(6)
    linear, angular = s[:3], s[3:]
    if np.linalg.norm(angular) > 0.5:
        return "revolute", _clean(angular / np.linalg.norm(angular))
    if np.linalg.norm(linear) > 0.5:
        return "prismatic", _clean(linear / np.linalg.norm(linear))
    raise ChainError(f"joint {model.names[jid]} ({pin.JointModel(jmodel).shortname()}) "
                     "has no revolute or prismatic axis")


class ChainBuilder:
    """Symbolic placements of joint frames in base_link for one robot model."""

    def __init__(self, urdf_xml: str, base_link: str, posture: Mapping[str, float],
                 symbols: Mapping[str, ca.SX]) -> None:
        import pinocchio as pin

        self.model = pinocchio_model(urdf_xml)
        self.data = self.model.createData()
        q = pin.neutral(self.model)
        pin.forwardKinematics(self.model, self.data, q)  # fills the motion subspaces
        self.posture = dict(posture)
        self.symbols = dict(symbols)
        base_frame = self.model.frames[self.model.getFrameId(base_link, pin.FrameType.BODY)]
        # Chains below base_link's joint are built from that joint's frame, so whatever holds
        # the base up (a floating or planar joint to a world link) never enters them.
        self._top = int(base_frame.parentJoint)
        self._base_placement = base_frame.placement  # base_link in that joint's frame
        self._poses: dict[tuple[int, int], Pose] = {}

    def _compose(self, pose: Pose, placement: Any) -> Pose:
        rot = ca.SX(_clean(np.asarray(placement.rotation)))
        trans = ca.SX(_clean(np.asarray(placement.translation)).reshape(3, 1))
        return Pose(pose.rotation @ rot, pose.rotation @ trans + pose.translation)

    def _top_of(self, jid: int) -> int:
        """The joint the chain of `jid` starts from: base_link's, when `jid` is below it,
        else the root (a leg hanging from a link base_link does not carry)."""
        below = jid
        while below > self._top:
            below = self.model.parents[below]
        return self._top if below == self._top else 0

    def _joint_pose(self, jid: int, top: int) -> Pose:
        """Placement of joint `jid`'s frame in joint `top`'s frame (`jid` below `top`)."""
        key = (jid, top)
        if key in self._poses:
            return self._poses[key]
        if jid == top:
            pose = _identity()
        else:
            parent = self._joint_pose(self.model.parents[jid], top)
            pose = self._compose(parent, self.model.jointPlacements[jid])
            name = self.model.names[jid]
            value = self.symbols.get(name, self.posture.get(name, 0.0))
            kind, axis = _motion(self.model, self.data, jid)
            if kind == "revolute":
                pose = Pose(pose.rotation @ _rotation(axis, value), pose.translation)
            else:
                shift = ca.SX(axis.reshape(3, 1)) * value
                pose = Pose(pose.rotation, pose.rotation @ shift + pose.translation)
        self._poses[key] = pose
        return pose

    def joint_frame(self, joint: str) -> Pose:
        """Placement of `joint`'s frame in base_link at its own position 0 (a wheel's spin
        angle does not move its circle)."""
        jid = self.model.getJointId(joint)
        if jid >= self.model.njoints:
            raise ChainError(f"joint {joint} is not a movable joint of the model")
        parent = self.model.parents[jid]
        top = self._top_of(parent)
        base_joint = _identity() if top == self._top else self._joint_pose(self._top, 0)
        base = self._compose(base_joint, self._base_placement)
        frame = self._compose(self._joint_pose(parent, top), self.model.jointPlacements[jid])
        rot = base.rotation.T
        return Pose(rot @ frame.rotation, rot @ (frame.translation - base.translation))

    def chain_joints(self, joint: str) -> list[str]:
        """The movable joints between base_link (or the root, when `joint` is not below
        base_link) and `joint` (excluded), base first."""
        jid = self.model.getJointId(joint)
        names: list[str] = []
        parent = self.model.parents[jid]
        top = self._top_of(parent)
        while parent > top:
            names.append(self.model.names[parent])
            parent = self.model.parents[parent]
        return names[::-1]


def unit_up(axis: ca.SX) -> ca.SX:
    """The base's z made perpendicular to the spin axis `axis` (unit)."""
    z = ca.SX(np.array([[0.0], [0.0], [1.0]]))
    perpendicular = z - ca.dot(z, axis) * axis
    return perpendicular / ca.sqrt(ca.dot(perpendicular, perpendicular))


