"""What the <ros2_control> templates see: each hardware profile as rows (plugin, params,
components with their interfaces), the hardware table of the README and how to bring the
robot up with each profile. One template fragment prints any TagView; nothing in the
templates depends on which profile it is. The claimed interfaces are also blocks of rows
(state_groups, command_groups): core::State, its sanitising and the adapter's reads and
writes are loops over them, with no fixed offsets.
"""

from __future__ import annotations

from dataclasses import dataclass

from generator.base.literals import yaml_double
from generator.model import hardware as hw
from generator.model import interface_use
from generator.model.distros import DISTROS
from generator.model.features import features
from generator.model.robot import Robot


@dataclass(frozen=True)
class InterfaceRow:
    name: str
    initial: str  # the initial_value <param>; "" for none


@dataclass(frozen=True)
class ComponentRow:
    tag: str  # joint | gpio
    name: str
    params: tuple[tuple[str, str], ...]
    commands: tuple[InterfaceRow, ...]
    states: tuple[InterfaceRow, ...]
    note: str  # a comment inside the component ("" for none)


@dataclass(frozen=True)
class TagView:
    """One <ros2_control> tag."""

    plugin: str
    params: tuple[tuple[str, str], ...]
    components: tuple[ComponentRow, ...]
    note: str  # a comment at the top of the tag ("" for none)


@dataclass(frozen=True)
class DistributorJoint:
    """A joint (and its link) the macro adds so that the tag's distributor <joint> exists in
    the URDF (ros2_control on Jazzy refuses a <joint> that is not, or is fixed)."""

    joint: str
    link: str


@dataclass(frozen=True)
class Variant:
    """What the macro emits for one value of use_mock_hardware ("" = either)."""

    condition: str  # "" | unless | if  (xacro:unless/if value="${use_mock_hardware}")
    tag: TagView
    distributor_joints: tuple[DistributorJoint, ...]
    gazebo: hw.GazeboPlugin | None


@dataclass(frozen=True)
class MotorRow:
    """One line of the README's hardware table (texts, "" where unknown)."""

    joint: str
    id: str
    bus: str
    transmission: str
    position: str
    velocity: str
    effort: str
    second_encoder: str
    resolutions: str


@dataclass(frozen=True)
class BringupRow:
    profile: str
    current: bool
    needs: str
    command: str


@dataclass(frozen=True)
class FieldView:
    """One interface of a component's block and the core::State / core::Commands member."""

    member: str
    offset: int  # its index within one component's block
    # A failed read of a leg position makes the posture kinematics use the commanded posture.
    leg_check: bool = False


@dataclass(frozen=True)
class InterfaceGroup:
    """A block of claimed interfaces, `stride` per component, as the adapter indexes them."""

    base: str  # C++ constant of its first index (kMotorStateBase, ...)
    start: str  # C++ expression of that index
    count: str  # core constant of its components ("" = one component: the system)
    size: int  # components in this robot (0: the adapter reads or writes none)
    motor: str  # C++ expression of the core index of the loop's component i
    fields: tuple[FieldView, ...]

    @property
    def stride(self) -> int:
        return len(self.fields)

    @property
    def end(self) -> str:
        """C++ expression of the index after the block."""
        return f"{self.base} + {self.stride}" + (f" * core::{self.count}" if self.count else "")


def _groups(blocks: list[tuple[str, str, int, str, tuple[FieldView, ...]]]
            ) -> tuple[InterfaceGroup, ...]:
    """Consecutive blocks (base name, count, size, motor, fields), each starting where the one
    before ends; blocks without fields are left out."""
    out: list[InterfaceGroup] = []
    for base, count, size, motor, fields in blocks:
        if fields:
            out.append(InterfaceGroup(base, out[-1].end if out else "0", count, size, motor,
                                      fields))
    return tuple(out)


STATE_BLOCKS = {"joint": ("kMotorStateBase", "kNumMotors"),
                "second_encoder": ("kSecondEncoderStateBase", "kNumSecondEncoders"),
                "distributor": ("kDistributorStateBase", "kNumDistributors"),
                "system": ("kSystemStateBase", "")}


def state_groups(robot: Robot, legs_checked: bool) -> tuple[InterfaceGroup, ...]:
    """The state interfaces in claim order (hw.claims), one block per component kind."""
    interfaces, f = robot.hardware.interfaces, features(robot)
    sizes = {"joint": len(robot.motors),
             "second_encoder": sum(m.second_encoder for m in robot.motors),
             "distributor": len(robot.distributors), "system": 1}
    blocks = []
    for kind in hw.STATE_KINDS:
        base, count = STATE_BLOCKS[kind]
        fields = tuple(FieldView(x.member, k, legs_checked and kind == "joint" and
                                 x.interface == "position")
                       for k, x in enumerate(interface_use.states(interfaces, f, kind)))
        blocks.append((base, count, sizes[kind], "i", fields))
    return _groups(blocks)


def command_groups(robot: Robot) -> tuple[InterfaceGroup, ...]:
    """The command interfaces in claim order: the wheels' block, then the joints'."""
    interfaces, f = robot.hardware.interfaces, features(robot)
    wheels = sum(m.role == "wheel" for m in robot.motors)

    def fields(wheel: bool) -> tuple[FieldView, ...]:
        return tuple(FieldView(x.member, k)
                     for k, x in enumerate(interface_use.commands(interfaces, f, wheel)))

    return _groups([("kWheelCommandBase", "kNumWheels", wheels, "i", fields(True)),
                    ("kJointCommandBase", "kNumJoints", len(robot.motors) - wheels,
                     "core::kNumWheels + i", fields(False))])


@dataclass(frozen=True)
class HardwareView:
    profile: str
    interfaces: str
    system_name: str
    plugin: str
    macro_params: str  # the params attribute of the xacro macro
    controllers_file: str  # the generated controllers YAML, as a xacro path ($(find ...))
    variants: tuple[Variant, ...]
    mock_switch: bool  # use_mock_hardware="true" swaps the tag for the mock one
    mock: TagView  # the mock variant (also the tag of the mock URDF)
    gazebo: hw.GazeboPlugin | None
    clock_bridge: str  # ros_gz_bridge argument for /clock ("" without Gazebo)
    exec_depends: tuple[str, ...]  # run-time packages of the profile (released ones)
    workspace_packages: tuple[hw.WorkspacePackage, ...]  # its unreleased ones
    motor_rows: tuple[MotorRow, ...]
    distributor_rows: tuple[tuple[str, str, str, str], ...]  # name, id, bus, resolutions
    bringup: tuple[BringupRow, ...]
    state_groups: tuple[InterfaceGroup, ...]  # core::State, read from the state interfaces
    command_groups: tuple[InterfaceGroup, ...]  # written from core::Commands


def _initial_position(robot: Robot, joint: str) -> str:
    """0 clamped into the URDF limits (a state the robot can be in)."""
    fact = robot.facts.joints[joint]
    lim = fact.limits
    if fact.bounded and lim and lim.lower is not None and lim.upper is not None:
        return yaml_double(min(max(0.0, lim.lower), lim.upper))
    return "0.0"


MOCK_INITIAL = {"temperature": "25.0", "voltage": "48.0"}


def _initial(robot: Robot, claim: hw.Claim) -> str:
    if claim.interface == "position" and claim.joint:
        return _initial_position(robot, claim.joint)
    return MOCK_INITIAL.get(claim.interface, "0.0")


def hardware_rows(robot: Robot) -> tuple[hw.Motor, ...]:
    return interface_use.motor_rows(robot)


def _claims(robot: Robot) -> tuple[hw.Claim, ...]:
    """What the controller claims (also the adapter's kCommandInterfaces/kStateInterfaces)."""
    return interface_use.claims(robot)


def _listed(robot: Robot, plugin: str, params: tuple[tuple[str, str], ...]) -> TagView:
    """A tag listing every claimed interface with an initial value, joints as <joint> and
    everything else as <gpio> (mock_components/GenericSystem and custom plugins)."""
    components: dict[tuple[str, str], tuple[list[InterfaceRow], list[InterfaceRow]]] = {}
    for c in _claims(robot):
        tag = "joint" if c.kind == "joint" else "gpio"
        commands, states = components.setdefault((tag, c.component), ([], []))
        if c.command:
            commands.append(InterfaceRow(c.interface, ""))
        else:
            states.append(InterfaceRow(c.interface, _initial(robot, c)))
    return TagView(plugin, params, tuple(
        ComponentRow(tag, name, (), tuple(cmds), tuple(states), "")
        for (tag, name), (cmds, states) in components.items()), "")


def _pi3hat(robot: Robot) -> TagView:
    """The real plugin's tag: every motor and distributor a <joint> with all its params;
    the interfaces listed are exactly what the plugin exports for it."""
    h = robot.hardware
    rows = []
    for m in h.motors:
        exports = hw.motor_exports(m)
        own = tuple(InterfaceRow(s, "") for c, s in exports if c == m.joint)
        extra = [f"{c}/{s}" for c, s in exports if c != m.joint]
        rows.append(ComponentRow("joint", m.joint, hw.motor_params(m),
                                 tuple(InterfaceRow(c, "") for c in hw.HW_COMMANDS), own,
                                 f"also exports {', '.join(extra)}" if extra else ""))
    for d in h.distributors:
        rows.append(ComponentRow("joint", d.name, hw.distributor_params(d), (),
                                 tuple(InterfaceRow(s, "") for _, s in hw.distributor_exports(d)),
                                 ""))
    states = ", ".join(f"{hw.PI3HAT_SYSTEM}/{s}" for s in hw.SYSTEM_STATES)
    return TagView(h.plugin, h.parameters, tuple(rows),
                   f"{h.plugin} exports its system states {states} (named {hw.PI3HAT_SYSTEM} "
                   "whatever this tag's name) and, per joint, the interfaces listed here")


def _gazebo(robot: Robot) -> TagView:
    rows = []
    for c in _claims(robot):
        if c.command:
            rows.append(ComponentRow("joint", c.component, (), (InterfaceRow(c.interface, ""),),
                                     (InterfaceRow("position", _initial_position(robot,
                                                                                 c.joint)),
                                      InterfaceRow("velocity", "0.0"),
                                      InterfaceRow("effort", "")), ""))
    return TagView(robot.hardware.plugin, robot.hardware.parameters, tuple(rows), "")


def _tag(robot: Robot) -> TagView:
    h, profile = robot.hardware, hw.PROFILES[robot.hardware.profile]
    if profile.motor_table:
        return _pi3hat(robot)
    if profile.gazebo:
        return _gazebo(robot)
    return _listed(robot, h.plugin, h.parameters)


def _variants(robot: Robot, mock: TagView) -> tuple[Variant, ...]:
    h, profile = robot.hardware, hw.PROFILES[robot.hardware.profile]
    if profile.mock_only:
        return (Variant("", mock, (), None),)
    joints = tuple(DistributorJoint(d.name, hw.distributor_link(d.name)) for d in h.distributors
                   if profile.motor_table and d.name not in robot.facts.joints)
    return (Variant("unless", _tag(robot), joints, h.gazebo), Variant("if", mock, (), None))


def _num(value: float | None) -> str:
    return "" if value is None else yaml_double(value)


def _motor_row(m: hw.MotorSettings) -> MotorRow:
    lim = m.limits
    position = f"[{_num(lim.min_position)}, {_num(lim.max_position)}]" \
        if lim.min_position or lim.max_position else "none"
    bits = {param: b for param, b in m.resolutions.items() if b}
    short = ", ".join(f"{param.removesuffix('_res')} {b}" for param, b in bits.items())
    encoder = (f"source {m.second_encoder_source}, transmission "
               f"{_num(m.second_encoder_transmission)}") if m.second_encoder_source >= 0 else ""
    return MotorRow(m.joint, "" if m.id is None else str(m.id),
                    "" if m.bus is None else str(m.bus), _num(m.values["transmission"]),
                    position, _num(lim.max_velocity) if lim.max_velocity else "none",
                    _num(lim.max_effort), encoder, short)


def _bringup(robot: Robot, package: str, name: str) -> tuple[BringupRow, ...]:
    launch = f"ros2 launch {package} {name}_control.launch.py"
    here = hw.PROFILES[robot.hardware.profile]
    return tuple(BringupRow(p.name, p is here, p.bringup_needs, p.bringup.format(launch=launch))
                 for p in hw.PROFILES.values())


def hardware_view(robot: Robot, package: str, legs_checked: bool = False) -> HardwareView:
    """`legs_checked`: the core's posture kinematics needs to know a leg position failed."""
    h, profile = robot.hardware, hw.PROFILES[robot.hardware.profile]
    mock = _listed(robot, hw.MOCK_PLUGIN, h.mock_parameters)
    params = f"name:={h.system_name} use_mock_hardware:=false"
    if any(d.name not in robot.facts.joints for d in h.distributors) and profile.motor_table:
        params += f" distributor_parent:={robot.urdf.base_link}"
    if h.gazebo:  # a default with a space would split the params attribute: a property
        params += f" controllers_file:=${{{robot.name}_controllers_file}}"
    has_table = any(m.id is not None or m.values["transmission"] is not None for m in h.motors)
    return HardwareView(
        profile=h.profile, interfaces=h.interfaces, system_name=h.system_name, plugin=h.plugin,
        macro_params=params,
        controllers_file=f"$(find {package})/config/{robot.name}_controllers.yaml",
        variants=_variants(robot, mock), mock=mock, gazebo=h.gazebo,
        clock_bridge=DISTROS[robot.ros.distro].clock_bridge if h.gazebo else "",
        mock_switch=not profile.mock_only,
        exec_depends=profile.exec_depends(h.plugin),
        workspace_packages=hw.workspace_packages(h.plugin),
        motor_rows=tuple(_motor_row(m) for m in h.motors) if has_table else (),
        distributor_rows=tuple(
            (d.name, "" if d.id is None else str(d.id), str(d.bus),
             ", ".join(f"{k} {b}" for k, b in d.resolutions.items() if b))
            for d in h.distributors) if profile.motor_table or any(
                d.id is not None for d in h.distributors) else (),
        bringup=_bringup(robot, package, robot.name),
        state_groups=state_groups(robot, legs_checked), command_groups=command_groups(robot))

