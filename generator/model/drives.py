"""The drive types: what each drive is in a description and in the model.

One class per drive (its name, its wheel positions, which twist axes it can observe, the
`wheels.*` keys only it accepts, its JSON-schema fragment and the typed model of its declared
geometry); omni and rollers share RollerWheels (named wheels anywhere; omni: the roller along
the rolling direction). `DRIVES` is the registry. No other module compares a drive's name:
it asks the registry (`drive(name)`) and reads the class. The kinematics of each drive (its
no-slip rows as CasADi expressions) are generator/kinematics/drives.py's, keyed by the same
names.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, ClassVar

NONE = "none"  # wheels without an IK: only zeroed
DEFAULT_MECANUM_ANGLE = 135.0


@dataclass(frozen=True)
class MecanumGeometry:
    """The declared geometry of a mecanum base (None: derive from the URDF)."""

    driveshaft: tuple[float, float] | None  # (x, y) [m]
    mecanum_angle: float  # [deg]; the default when not declared (doc tells which)


@dataclass(frozen=True)
class DifferentialGeometry:
    """The declared geometry of a differential (skid-steer) base."""

    track_width: float | None  # [m]


@dataclass(frozen=True)
class OmniGeometry:
    """An omni base declares no geometry: each wheel's contact point, rolling direction and
    radius are the URDF's."""


@dataclass(frozen=True)
class RollerGeometry:
    """Roller wheels anywhere: each wheel's contact point, rolling direction and radius are
    the URDF's; its contact roller's axis the URDF's modelled rollers' or declared here."""

    # wheel name -> the ground-plane direction of its contact roller's axis, anticlockwise
    # from base_link's +x seen from above [deg] (a line: 135 and -45 are the same axis)
    roller_axes: Mapping[str, float]


DriveGeometry = MecanumGeometry | DifferentialGeometry | OmniGeometry | RollerGeometry
WHEEL_NAME = "^[A-Z][A-Z0-9_]*$"  # a freely named wheel (drives with `named` positions)


class Drive:
    """A drive with an IK. Subclasses set the class attributes and `geometry`."""

    name: ClassVar[str]
    # position -> (sx, sy): +1 front / -1 hind (0: along the side), +1 left / -1 right;
    # the order is the IK row order
    positions: ClassVar[Mapping[str, tuple[int, int]]]
    grouped: ClassVar[bool]  # several joints per position (a list), else exactly one
    axes: ClassVar[str]  # the twist axes the wheels observe and command
    rollers: ClassVar[bool]  # wheels of free rollers: nothing may slip along the contact roller
    keys: ClassVar[tuple[str, ...]]  # wheels.* keys only this drive accepts
    needs: ClassVar[str]  # what a description of this drive must give, for people
    # wheels.* key <- the omni_controller (seed) parameters it is migrated from; two seeds
    # make an {x, y} mapping
    seeds: ClassVar[tuple[tuple[str, tuple[str, ...]], ...]]
    # The wheels are named freely (wheels.joints: {name: joint}, in IK row order, at least
    # `min_wheels`) instead of at the fixed `positions`; where each sits is the URDF's.
    named: ClassVar[bool] = False
    min_wheels: ClassVar[int] = 0
    # positions a description may leave out (the others are required)
    optional: ClassVar[tuple[str, ...]] = ()
    # each wheel keeps its URDF radius (its ratio to the mean scales with wheel_rad), else the
    # IK assumes one radius for all and judges each wheel's against it
    own_radii: ClassVar[bool] = False

    @property
    def required(self) -> tuple[str, ...]:
        return tuple(p for p in self.positions if p not in self.optional)

    @property
    def holonomic(self) -> bool:
        """The wheels can drive and observe a lateral velocity."""
        return "y" in self.axes

    @property
    def columns(self) -> tuple[int, ...]:
        """The observable columns (vx 0, vy 1, wz 2) of the IK."""
        return tuple("xyz".index(a) for a in self.axes)

    @property
    def article(self) -> str:
        return "an" if self.name[0] in "aeiou" else "a"

    def left(self, position: str) -> bool:
        return self.positions.get(position, (0, 0))[1] > 0

    def geometry(self, wheels: Mapping[str, Any]) -> DriveGeometry:
        raise NotImplementedError

    def schema(self) -> dict[str, Any]:
        """The `allOf` entry of wheels in schemas/robot.schema.json for this drive."""
        others = [k for d in DRIVES.values() if d is not self for k in d.keys
                  if k not in self.keys]
        return {"if": {"properties": {"drive": {"const": self.name}}, "required": ["drive"]},
                "then": {"description": f"{self.article} {self.name} drive needs {self.needs}",
                         "required": ["joints"], "properties": {
                    "joints": self.joints_schema(),
                    **{k: {"not": {}} for k in dict.fromkeys(others)}}}}

    def joints_schema(self) -> dict[str, Any]:
        value = {"type": "array"} if self.grouped else {"type": "string"}
        if self.named:
            return {"minProperties": self.min_wheels, "additionalProperties": value}
        return {"required": list(self.required), "propertyNames": {"enum": list(self.positions)},
                "additionalProperties": value}


class Mecanum(Drive):
    """Four wheels at the corners of a rectangle (LF, LH, RF, RH), rollers in the X pattern,
    and optionally a middle pair (LM, RM: six wheels) on the y axis of the base, its rollers
    like the front pair's."""

    name = "mecanum"
    positions = MappingProxyType({"LF": (1, 1), "LM": (0, 1), "LH": (-1, 1),
                                  "RF": (1, -1), "RM": (0, -1), "RH": (-1, -1)})
    optional = ("LM", "RM")
    grouped = False
    axes = "xyz"
    rollers = True
    keys = ("driveshaft", "mecanum_angle")
    needs = ("the wheel joints LF, LH, RF and RH (and LM, RM for a middle pair), one joint "
             "each")
    seeds = (("driveshaft", ("driveshaft_x", "driveshaft_y")),
             ("mecanum_angle", ("mecanum_angle",)))
    # The roller angles the controller accepts (its parameter row renders both rules): within
    # ANGLE_RANGE deg (rollers along the wheel axis give no traction) and |cot| >= MIN_COT
    # (rollers along the rolling direction lose the lateral axis). Validation refuses the same.
    ANGLE_RANGE = (6.0, 174.0)
    MIN_COT = 0.1

    @classmethod
    def angle_problem(cls, angle: float) -> str:
        """Why the controller would refuse a roller angle [deg]; "" when it accepts it."""
        lo, hi = cls.ANGLE_RANGE
        if not lo <= angle <= hi:
            return (f"{angle:g} deg puts the rollers (almost) parallel to the wheel axis; the "
                    f"controller accepts {lo:g} to {hi:g} deg (mecanum angles are typically "
                    "45 or 135)")
        if abs(math.cos(math.radians(angle)) / math.sin(math.radians(angle))) < cls.MIN_COT:
            return (f"{angle:g} deg puts the contact rollers (almost) along the rolling "
                    "direction: the base cannot move sideways and its lateral velocity is "
                    "unobservable; use an angle at least 6 deg from 90")
        return ""

    @staticmethod
    def diagonal(sx: int, sy: int) -> int:
        """The roller diagonal rho of the wheel at (sx, sy): the X pattern sx sy at the
        corners (LF, RH +1; LH, RF -1), the front pair's (sy) in the middle."""
        return sx * sy if sx else sy

    def geometry(self, wheels: Mapping[str, Any]) -> MecanumGeometry:
        shaft = wheels.get("driveshaft")
        return MecanumGeometry((float(shaft["x"]), float(shaft["y"])) if shaft else None,
                               float(wheels.get("mecanum_angle", DEFAULT_MECANUM_ANGLE)))


class Differential(Drive):
    name = "differential"
    positions = MappingProxyType({"LEFT": (0, 1), "RIGHT": (0, -1)})
    grouped = True
    axes = "xz"
    rollers = False
    keys = ("track_width",)
    own_radii = True  # several wheels a side, of different radii
    needs = "the wheel joints LEFT and RIGHT, a list of joints each"
    seeds = (("track_width", ("track_width",)),)

    def geometry(self, wheels: Mapping[str, Any]) -> DifferentialGeometry:
        width = wheels.get("track_width")
        return DifferentialGeometry(None if width is None else float(width))


class RollerWheels(Drive):
    """Three or more wheels named freely anywhere, each touching the ground with a roller
    that turns freely: each wheel constrains only the contact velocity along its contact
    roller's axis c (omni: c is the rolling direction; mecanum: c at 45 deg to it). Where each
    wheel sits, how it rolls and its radius are the URDF's."""

    positions = MappingProxyType({})
    named = True
    own_radii = True
    min_wheels = 3
    grouped = False
    axes = "xyz"
    seeds = ()
    # The contact roller's axis at least this far from the wheel axis [deg] (closer, the
    # roller gives no traction): Mecanum.ANGLE_RANGE's bound; MIN_TRACTION the |cos| between
    # that axis and the rolling direction it allows
    MIN_ROLLER_ANGLE = Mecanum.ANGLE_RANGE[0]
    MIN_TRACTION = math.sin(math.radians(MIN_ROLLER_ANGLE))


class Omni(RollerWheels):
    """Omni wheels (rollers at 90 deg to the wheel plane) anywhere: each wheel constrains
    only the velocity along its rolling direction at its contact point."""

    name = "omni"
    rollers = False  # the contact roller is along the wheel axis: free, not a constraint
    keys = ()
    needs = "three or more wheel joints, named freely ({W1: joint, W2: joint, W3: joint})"

    def geometry(self, wheels: Mapping[str, Any]) -> OmniGeometry:
        return OmniGeometry()


class Rollers(RollerWheels):
    """Mecanum (or any roller) wheels anywhere, any number: each wheel's contact roller axis
    from the URDF's modelled rollers or `wheels.roller_axes`; the mecanum rows of Mecanum's
    rectangle without its fixed positions."""

    name = "rollers"
    rollers = True
    keys = ("roller_axes",)
    needs = ("three or more wheel joints, named freely ({W1: joint, ...}), each wheel's "
             "rollers modelled in the URDF or its contact roller axis in wheels.roller_axes")

    def geometry(self, wheels: Mapping[str, Any]) -> RollerGeometry:
        axes = wheels.get("roller_axes") or {}
        return RollerGeometry(MappingProxyType({str(k): float(v) for k, v in axes.items()}))


DRIVES: dict[str, Drive] = {d.name: d for d in (Mecanum(), Differential(), Omni(),
                                                 Rollers())}
NAMES = (*DRIVES, NONE)  # what wheels.drive accepts
# Every wheel position of every drive, in the order the description lists them
POSITIONS = tuple(dict.fromkeys(p for d in DRIVES.values() for p in d.positions))


# The seed parameters of every drive's geometry
SEEDS = tuple(s for d in DRIVES.values() for _, names in d.seeds for s in names)
# Where wheel joints of a drive without an IK are read from (as before the registry)
UNDRIVEN_POSITIONS = tuple(p for d in DRIVES.values() if d.grouped for p in d.positions)


def drive(name: str | None) -> Drive | None:
    """The drive called `name`; None for `none` (or an unknown name: schema-invalid)."""
    return DRIVES.get(name or NONE)


def schema_fragments() -> list[dict[str, Any]]:
    """The drive-dependent `allOf` of wheels: one entry per drive, then the keys that
    apply to no drive without an IK."""
    only_ik = [k for d in DRIVES.values() for k in d.keys]
    return [*(d.schema() for d in DRIVES.values()),
            {"if": {"not": {"properties": {"drive": {"enum": list(DRIVES)}},
                            "required": ["drive"]}},
             "then": {"properties": {
                 "joints": {"propertyNames": {"enum": list(POSITIONS)}},
                 **{k: {"not": {}} for k in dict.fromkeys(
                     ["radius", *only_ik, "mode", "twist_filter", "kinematics",
                      "motion_limits"])}}}}]
