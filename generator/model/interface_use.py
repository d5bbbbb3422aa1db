"""What each interface is for: one row per interface of the interface sets (model/hardware.py),
naming who reads or writes it and why, from which the claimed interfaces follow.

An interface is claimed when its set lists it and one of its users is enabled: `CORE` (the
core's own loop: odometry, IK, PD targets, trajectories), a feature (model/features.py) or an
endpoint (model/endpoints.py key, enabled with its feature). Everything that depends on the
claims reads them from here: kCommandInterfaces / kStateInterfaces, the blocks of core::State
and the adapter's reads and writes (render/hardware_view.py), the <ros2_control> tags of the
mock and Gazebo, and the README's table of claimed interfaces with these reasons.

The topics omni_controller publishes keep their contents (the robots' bags record them): a
state a topic carries stays claimed while that topic is published, whether the core reads it
or not. The command rules are those of the real plugin, pi3hat_hw_interface's
Actuator_Manager (CentroEPiaggio/Pi3hat_robotic_systems, commit 297f2a1): it exports all five
command interfaces of every motor and sends, in every write(), one moteus position-mode
command built from all five (MakeCommand: position, velocity, feedforward torque, kp_scale,
kd_scale); an interface no controller claims keeps its initial value (CommandStruct:
position = position_offset, velocity 0, effort 0, kp_scale 1, kd_scale 1). ros2_control
itself lets a controller claim any subset of what a component exports. omni_controller (the
Mulinex SBC workspace's src/omni_controller) claims on the hardware all five commands of every
motor and every state above whether its topic is published or not (Pi3Hat/*, package_loss
without pub_performance); in sim what the sim set claims here.

The query resolutions of the motor table follow from what the set can claim (hardware.table),
not from this table: none of the rows that a feature can switch off has a resolution.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, lru_cache

from generator.base.recent import Recent
from generator.model import endpoints, hardware
from generator.model.features import Features, features
from generator.model.robot import Robot

CORE = "core"  # the core reads or writes it in every cycle
# The claims and the README's rows of a robot follow from its interface set, motor rows,
# distributors and features alone (USES and the sets are constants): a fleet's variants share
# them, kept under exactly those (base/recent.py).
KEPT = 64
FEATURE_TEXT = {"safety": "the safety supervisor"}  # a feature user, as the README names it


@dataclass(frozen=True)
class Use:
    """One interface of a component kind: who reads (state) or writes (command) it, and why."""

    interface: str
    command: bool
    kind: str  # joint | second_encoder | distributor | system
    role: str  # wheel | joint: the motors it is for ("" every motor, or not a motor)
    users: tuple[str, ...]  # CORE, Features fields, endpoint keys; () = never claimed
    why: str

    def applies(self, kind: str, command: bool, interface: str, wheel: bool) -> bool:
        return (self.kind == kind and self.command == command and self.interface == interface
                and self.role in ("", "wheel" if wheel else "joint"))


_JOINTS_STATE = f"`{endpoints.endpoint('joints_state').name}`"
_PERFORMANCE = f"`{endpoints.endpoint('performance').name}`"
_DISTRIBUTORS = f"`{endpoints.endpoint('distributors').name}`"
_WHEEL_CMD = f"`{endpoints.endpoint('wheel_command').name}`"
_REFERENCE = f"`{endpoints.endpoint('reference').name}`"

USES: tuple[Use, ...] = (
    # Commands of a wheel.
    Use("position", True, "joint", "wheel", (CORE,),
        "the plugin drives every motor in moteus position mode: the core writes the measured "
        "position (kp_scale 0) or where the wheel is locked (kp_scale 1); unclaimed, the "
        "plugin would keep its initial position_offset at kp_scale 1 and pull the wheel back"),
    Use("velocity", True, "joint", "wheel", (CORE,),
        "the wheel rate of the IK, of the direct command, or 0 while the wheels are held"),
    Use("effort", True, "joint", "wheel", (),
        "not claimed on the hardware: the core's feedforward torque of a wheel is 0 in every "
        "mode, which is the plugin's initial value, sent in every command"),
    Use("kp_scale_value", True, "joint", "wheel", (CORE, "wheel_command"),
        f"0 to follow the velocity, 1 to lock the wheel, 0 released; {_WHEEL_CMD} sets it "
        "(the plugin's initial 1 would add a position loop)"),
    Use("kd_scale_value", True, "joint", "wheel", (CORE, "wheel_command"),
        f"the velocity loop's gain, 0 released; {_WHEEL_CMD} sets it"),
    # Commands of a joint (the sim set: effort from the core's PD law).
    Use("position", True, "joint", "joint", (CORE, "reference"),
        f"the PD target of {_REFERENCE}, the postures and the critical strategy"),
    Use("velocity", True, "joint", "joint", (CORE, "reference"),
        f"the PD target's velocity ({_REFERENCE}, trajectories)"),
    Use("effort", True, "joint", "joint", (CORE, "reference"),
        f"the feedforward torque of {_REFERENCE} (sim: the PD law's torque)"),
    Use("kp_scale_value", True, "joint", "joint", (CORE, "reference"),
        f"the stiffness of {_REFERENCE}, the postures and damping; 0 released"),
    Use("kd_scale_value", True, "joint", "joint", (CORE, "reference"),
        f"the damping of {_REFERENCE} and the postures; 0 released"),
    # States of a motor.
    Use("position", False, "joint", "", (CORE, "joints_state"),
        f"odometry, the wheel lock, the leg posture, trajectory starts; {_JOINTS_STATE}"),
    Use("velocity", False, "joint", "", (CORE, "joints_state"),
        f"odometry, the sim PD law; {_JOINTS_STATE}"),
    Use("effort", False, "joint", "", ("joints_state",),
        f"carried by {_JOINTS_STATE} (omni_controller's), not read by the core"),
    Use("temperature", False, "joint", "", ("safety", "joints_state"),
        f"the safety supervisor's temperature average; carried by {_JOINTS_STATE}"),
    Use("q_current", False, "joint", "", ("joints_state",),
        f"carried by {_JOINTS_STATE} (current), not read by the core"),
    Use("package_loss", False, "joint", "", ("performance",),
        f"carried by {_PERFORMANCE} (pack_loss) only"),
    Use("position", False, "second_encoder", "", ("joints_state",),
        f"declared second encoders only; carried by {_JOINTS_STATE} (sec_enc_pos)"),
    Use("velocity", False, "second_encoder", "", ("joints_state",),
        f"declared second encoders only; carried by {_JOINTS_STATE} (sec_enc_vel)"),
    Use("voltage", False, "distributor", "", ("safety", "distributors"),
        f"the safety supervisor's battery voltage; carried by {_DISTRIBUTORS}"),
    Use("current", False, "distributor", "", ("distributors",),
        f"carried by {_DISTRIBUTORS} only"),
    Use("temperature", False, "distributor", "", ("distributors",),
        f"carried by {_DISTRIBUTORS} only"),
    Use("validity_loss", False, "system", "", ("performance",),
        f"carried by {_PERFORMANCE} (valid) only"),
    Use("cycle_duration", False, "system", "", ("performance",),
        f"carried by {_PERFORMANCE} (cycle_dur) only"),
)


@cache
def use(kind: str, command: bool, interface: str, wheel: bool) -> Use:
    """The row of an interface of the sets; every interface a set lists has exactly one
    (USES is constant: each answer is looked up once per process)."""
    rows = [u for u in USES if u.applies(kind, command, interface, wheel)]
    assert len(rows) == 1, (kind, command, interface, wheel, rows)
    return rows[0]


def enabled_user(f: Features, user: str) -> bool:
    if user == CORE:
        return True
    if user in endpoints.BY_KEY:
        feature = endpoints.BY_KEY[user].feature
        return not feature or bool(getattr(f, feature))
    return bool(getattr(f, user))


def user_text(user: str) -> str:
    """A user as the README names it."""
    if user == CORE:
        return "the core"
    if user in endpoints.BY_KEY:
        return f"`{endpoints.BY_KEY[user].name}`"
    return FEATURE_TEXT.get(user, f"the {user.replace('_', ' ')} feature")


def keep(f: Features) -> hardware.Keep:
    """The predicate hardware.claims filters the set's interfaces with."""

    def claimed(kind: str, command: bool, interface: str, wheel: bool) -> bool:
        return any(enabled_user(f, u) for u in use(kind, command, interface, wheel).users)

    return claimed


@lru_cache(maxsize=KEPT)
def states(interfaces: str, f: Features, kind: str) -> tuple[hardware.Field, ...]:
    """The state interfaces of one component of `kind` that `f` claims in the set
    `interfaces` (hardware.InterfaceSet.states; kept for the next robots of the run)."""
    return hardware.INTERFACE_SETS[interfaces].states(kind, keep(f))


@lru_cache(maxsize=KEPT)
def commands(interfaces: str, f: Features, wheel: bool) -> tuple[hardware.Field, ...]:
    """The command interfaces of a wheel or joint motor that `f` claims in the set
    `interfaces` (hardware.InterfaceSet.commands; kept for the next robots of the run)."""
    return hardware.INTERFACE_SETS[interfaces].commands(wheel, keep(f))


Key = tuple[str, tuple[hardware.Motor, ...], tuple[str, ...], Features]


def _key(robot: Robot) -> Key:
    """All that claims() and table() read of `robot`."""
    return (robot.hardware.interfaces, motor_rows(robot), robot.distributors, features(robot))


_CLAIMS: Recent[Key, tuple[hardware.Claim, ...]] = Recent(KEPT)


def claims(robot: Robot) -> tuple[hardware.Claim, ...]:
    """What the controller of `robot` claims, in the adapter's order."""
    interfaces, motors, distributors, f = key = _key(robot)
    return _CLAIMS.kept(key, lambda: hardware.claims(hardware.INTERFACE_SETS[interfaces],
                                                     motors, distributors, keep(f)))


def motor_rows(robot: Robot) -> tuple[hardware.Motor, ...]:
    return tuple(hardware.Motor(m.name, m.role == "wheel", m.second_encoder)
                 for m in robot.motors)


@dataclass(frozen=True)
class UseRow:
    """One line of the README's table: an interface of one kind of component."""

    interface: str  # "<wheel>/position", "Pi3Hat/validity_loss"
    command: bool
    components: tuple[str, ...]
    users: tuple[str, ...]  # the enabled users, as the README names them
    why: str


def _pattern(c: hardware.Claim, wheel: bool) -> str:
    if c.kind == "joint":
        return f"<{('wheel' if wheel else 'joint') if c.command else 'motor'}>/{c.interface}"
    if c.kind == "second_encoder":
        return f"<joint>_second_encoder/{c.interface}"
    if c.kind == "distributor":
        return f"<distributor>/{c.interface}"
    return c.full


Rows = tuple[tuple[UseRow, ...], tuple[UseRow, ...]]
_TABLES: Recent[Key, Rows] = Recent(KEPT)


def table(robot: Robot) -> Rows:
    """(claimed, left unclaimed) rows of the README: every interface the set lists, grouped
    by kind of component, with its users and why."""
    key = _key(robot)
    return _TABLES.kept(key, lambda: _table(*key))


def _table(interfaces: str, motors: tuple[hardware.Motor, ...], distributors: tuple[str, ...],
           f: Features) -> Rows:
    iset = hardware.INTERFACE_SETS[interfaces]
    every = hardware.claims(iset, motors, distributors)
    wheels = {m.name for m in motors if m.wheel}
    rows: dict[tuple[str, bool], tuple[list[str], Use, bool]] = {}
    for c in every:
        wheel = c.joint in wheels
        u = use(c.kind, c.command, c.interface, wheel)
        claimed = any(enabled_user(f, x) for x in u.users)
        key = (_pattern(c, wheel), c.command)
        rows.setdefault(key, ([], u, claimed))[0].append(c.component)
    out: tuple[list[UseRow], list[UseRow]] = ([], [])
    for (name, command), (components, u, claimed) in rows.items():
        users = tuple(user_text(x) for x in u.users if enabled_user(f, x))
        out[0 if claimed else 1].append(UseRow(name, command, tuple(components), users, u.why))
    return tuple(out[0]), tuple(out[1])

