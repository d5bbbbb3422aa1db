"""Hardware profiles and the motor table: what drives the joints, as data.

A profile is a row (plugin per ROS distro, default interface set, what it refuses and why);
an interface set is a row of interface names. The motor table merges
`hardware.motor_defaults`, `hardware.motors.<joint>` and the URDF limits into one
`MotorSettings` per motor, and derives each query resolution from the interfaces the
controller claims. Later stages (checks, model, view) read these rows; none of them
branches on a profile name.

The pi3hat rules are those of the real plugin, `pi3hat_hw_interface/MoteusPi3Hat_Interface`
of CentroEPiaggio/Pi3hat_robotic_systems (branch main, commit 297f2a1, December 2025):
`src/moteus_pi3hat_interface.cpp` (on_init, exports), `include/pi3hat_hw_interface/
elem_info_parsers.hpp` (the param parsers), `actuator_manager.hpp/.cpp` (what is exported
for which resolution, the distributor bus check).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from generator.source.urdf import JointFact

# --- interface sets ------------------------------------------------------------------------

# (kind, command, interface, wheel) -> claimed: the rule of model/interface_use.py, which
# knows the features; None here = everything the set lists (what the set can claim).
Keep = Callable[[str, bool, str, bool], bool]

HW_COMMANDS = ("position", "velocity", "effort", "kp_scale_value", "kd_scale_value")
HW_MOTOR_STATES = ("position", "velocity", "effort", "temperature", "q_current", "package_loss")
SIM_MOTOR_STATES = ("position", "velocity", "effort")
SECOND_ENCODER_STATES = ("position", "velocity")
DISTRIBUTOR_STATES = ("voltage", "current", "temperature")
SYSTEM_STATES = ("validity_loss", "cycle_duration")
# The plugin exports its system states under this name, hard-coded, whatever the tag's name.
PI3HAT_SYSTEM = "Pi3Hat"


# The core::State member each state interface fills, per component kind; the core::Commands
# member each command interface is written from (the sim set's joints: the PD law's effort).
STATE_MEMBERS: Mapping[str, Mapping[str, str]] = {
    "joint": {"position": "position", "velocity": "velocity", "effort": "effort",
              "temperature": "temperature", "q_current": "current",
              "package_loss": "package_loss"},
    "second_encoder": {s: f"second_encoder_{s}" for s in SECOND_ENCODER_STATES},
    "distributor": {s: f"distributor_{s}" for s in DISTRIBUTOR_STATES},
    "system": {s: s for s in SYSTEM_STATES},
}
COMMAND_MEMBERS: Mapping[str, str] = {
    "position": "position", "velocity": "velocity", "effort": "effort",
    "kp_scale_value": "kp_scale", "kd_scale_value": "kd_scale"}
SIM_EFFORT = "sim_effort"


@dataclass(frozen=True)
class Field:
    """One interface of a component and the core member it fills (state) or is written from
    (command)."""

    interface: str
    member: str


@dataclass(frozen=True)
class InterfaceSet:
    """The interfaces a controller generated for this set claims."""

    name: str  # pi3hat | sim
    wheel_commands: tuple[str, ...]
    joint_commands: tuple[str, ...]
    motor_states: tuple[str, ...]
    second_encoder_states: tuple[str, ...]  # () when the set has no second encoders
    distributor_states: tuple[str, ...]
    system: str  # component of the system states ("" when none)
    system_states: tuple[str, ...]
    # Wheels velocity, joints effort from the core's PD law (sim_kp/sim_kd); nothing measured
    # but position, velocity and effort.
    sim: bool = False

    def states(self, kind: str, keep: Keep | None = None) -> tuple[Field, ...]:
        """The state interfaces of one component of `kind` (joint | second_encoder |
        distributor | system) that `keep` claims, in claim order, with their core::State
        members (the same for wheels and joints)."""
        names = {"joint": self.motor_states, "second_encoder": self.second_encoder_states,
                 "distributor": self.distributor_states, "system": self.system_states}[kind]
        return tuple(Field(n, STATE_MEMBERS[kind][n]) for n in names
                     if keep is None or keep(kind, False, n, False))

    def commands(self, wheel: bool, keep: Keep | None = None) -> tuple[Field, ...]:
        """The command interfaces of a wheel or joint motor that `keep` claims, with their
        core::Commands members."""
        names = self.wheel_commands if wheel else self.joint_commands
        effort = SIM_EFFORT if self.sim else "effort"
        return tuple(Field(n, effort if n == "effort" else COMMAND_MEMBERS[n]) for n in names
                     if keep is None or keep("joint", True, n, wheel))


STATE_KINDS = ("joint", "second_encoder", "distributor", "system")  # claim order

INTERFACE_SETS: Mapping[str, InterfaceSet] = {
    "pi3hat": InterfaceSet("pi3hat", HW_COMMANDS, HW_COMMANDS, HW_MOTOR_STATES,
                           SECOND_ENCODER_STATES, DISTRIBUTOR_STATES, PI3HAT_SYSTEM,
                           SYSTEM_STATES),
    "sim": InterfaceSet("sim", ("velocity",), ("effort",), SIM_MOTOR_STATES, (), (), "", (),
                        sim=True),
}

# --- profiles ------------------------------------------------------------------------------

PI3HAT_PLUGIN = "pi3hat_hw_interface/MoteusPi3Hat_Interface"
MOCK_PLUGIN = "mock_components/GenericSystem"


@dataclass(frozen=True)
class WorkspacePackage:
    """A plugin package no ROS distribution releases: rosdep cannot install it, so the
    generated package does not depend on it (mock and Gazebo runs do not need it) and its
    README says where the robot's workspace gets it."""

    name: str
    repository: str
    path: str  # the package's folder inside the repository


# pi3hat_hw_interface is in no rosdistro index (humble, jazzy); its source is
# CentroEPiaggio/Pi3hat_robotic_systems (top-level folder pi3hat_hw_interface).
UNRELEASED: Mapping[str, WorkspacePackage] = {
    "pi3hat_hw_interface": WorkspacePackage(
        "pi3hat_hw_interface", "https://github.com/CentroEPiaggio/Pi3hat_robotic_systems",
        "pi3hat_hw_interface"),
}


def _plugin_package(plugin: str) -> str:
    package = plugin.split("/")[0] if "/" in plugin else ""
    return package if package != "mock_components" and package.islower() else ""


def workspace_packages(plugin: str) -> tuple[WorkspacePackage, ...]:
    package = _plugin_package(plugin)
    return (UNRELEASED[package],) if package in UNRELEASED else ()


@dataclass(frozen=True)
class GazeboPlugin:
    """The Gazebo system plugin that runs the controller_manager inside the simulator."""

    filename: str
    name: str


@dataclass(frozen=True)
class Profile:
    name: str
    plugins: Mapping[str, str]  # ROS distro -> pluginlib name ({} = hardware.custom.plugin)
    default_interfaces: str
    refuses: Mapping[str, str]  # interface set -> why this profile cannot drive it
    # What its plugin exports per joint (None: whatever the tag lists, as mock/custom do)
    joint_commands: tuple[str, ...] | None = None
    joint_states: tuple[str, ...] | None = None
    gazebo: Mapping[str, GazeboPlugin] | None = None  # ROS distro -> Gazebo system plugin
    launch_depends: tuple[str, ...] = ()  # run-time packages of its bring-up
    # Its tag carries the motor table (ids, buses, gains, driver limits, resolutions): the
    # rules of the plugin that reads them apply to this profile only.
    motor_table: bool = False
    # Its <hardware> params, from the (defaulted) hardware section.
    params: Callable[[Mapping[str, Any]], tuple[tuple[str, str], ...]] = lambda _: ()
    # Its tag is mock_components/GenericSystem's: the macro needs no use_mock_hardware switch.
    mock_only: bool = False
    bringup_needs: str = ""  # what robot.yaml needs for it (the README's bring-up table)
    bringup: str = ""  # how to bring it up; {launch} = the package's launch command

    @property
    def custom_plugin(self) -> bool:
        """Its plugin is hardware.custom.plugin (the profile has no plugin of its own)."""
        return not self.plugins

    def plugin(self, distro: str, custom: str) -> str:
        return self.plugins.get(distro, custom)

    def exec_depends(self, plugin: str) -> tuple[str, ...]:
        """The released packages a generated package needs at run time for this profile:
        the plugin's (mock_components is part of hardware_interface; an UNRELEASED one comes
        from the robot's workspace) and the bring-up's."""
        package = _plugin_package(plugin)
        own = (package,) if package and package not in UNRELEASED else ()
        return tuple(sorted({*own, *self.launch_depends}))


def _param_text(value: Any) -> str:
    """A <param> value as ros2_control reads it (booleans lower case)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def mock_params(h: Mapping[str, Any]) -> tuple[tuple[str, str], ...]:
    """GenericSystem's <hardware> params that are on."""
    return tuple((k, "true") for k in ("calculate_dynamics", "disable_commands") if h["mock"][k])


def _custom_params(h: Mapping[str, Any]) -> tuple[tuple[str, str], ...]:
    return tuple((k, _param_text(v)) for k, v in sorted(h["custom"]["parameters"].items()))


PROFILES: Mapping[str, Profile] = {
    "pi3hat": Profile(
        "pi3hat", {"humble": PI3HAT_PLUGIN, "jazzy": PI3HAT_PLUGIN}, "pi3hat",
        {"sim": "the pi3hat plugin runs every motor in moteus position mode: a controller of "
                "the sim interface set writes only velocity or effort and leaves the position "
                "command at 0 rad with the full KP gain; use `interfaces: pi3hat`"},
        motor_table=True, params=lambda h: pi3hat_hardware_params(h["pi3hat"]),
        bringup_needs="`profile: pi3hat` and the motor table",
        bringup="on the robot, a ros2_control_node whose robot_description calls the macro "
                "(the robot's bringup), then `{launch}`; or `{launch} "
                "start_controller_manager:=true robot_description_file:=<robot.urdf>`"),
    # gz_ros2_control (jazzy branch: src/gz_system.cpp, gz_hardware_plugins.xml) and its
    # Humble predecessor ign_ros2_control (humble branch: ign_hardware_plugins.xml) export
    # position/velocity/effort per joint only; GPIOs and other names are not simulated.
    "gazebo": Profile(
        "gazebo", {"humble": "ign_ros2_control/IgnitionSystem",
                   "jazzy": "gz_ros2_control/GazeboSimSystem"}, "sim", {},
        joint_commands=("position", "velocity", "effort"),
        joint_states=("position", "velocity", "effort"),
        gazebo={"humble": GazeboPlugin("ign_ros2_control-system",
                                       "ign_ros2_control::IgnitionROS2ControlPlugin"),
                "jazzy": GazeboPlugin("gz_ros2_control-system",
                                      "gz_ros2_control::GazeboSimROS2ControlPlugin")},
        launch_depends=("ros_gz_bridge", "ros_gz_sim"),
        bringup_needs="`profile: gazebo` (sim interfaces)",
        bringup="`{launch} sim_gazebo:=true`: Gazebo, robot_state_publisher, the spawned "
                "robot, the /clock bridge and the spawners"),
    "mock": Profile("mock", {"humble": MOCK_PLUGIN, "jazzy": MOCK_PLUGIN}, "pi3hat", {},
                    params=mock_params, mock_only=True,
                    bringup_needs="nothing: every package runs its own interfaces on "
                                  "mock_components/GenericSystem",
                    bringup="`{launch} use_mock_hardware:=true`"),
    "custom": Profile("custom", {}, "pi3hat", {}, params=_custom_params,
                      bringup_needs="`profile: custom` and custom.plugin",
                      bringup="`{launch} start_controller_manager:=true "
                              "robot_description_file:=<urdf>`"),
}

# --- pi3hat plugin params ------------------------------------------------------------------

# <hardware> params: Pi3hatConfInfo's closed set (any other name throws in on_init).
PI3HAT_HARDWARE_PARAMS = ("timeout_ns", "min_tx_wait_ns", "rx_baseline_wait_ns",
                          "rx_extra_wait_ns", "CPU_affinity", "request_attitude",
                          "mounting_deg_roll", "mounting_deg_pitch", "mounting_deg_yaw",
                          "attitude_hz")
DISTRIBUTOR_BUS = 5  # Distributor_Manager::SetDistributorParam throws for any other bus

# description key -> (plugin param, default; None: required); ActuatorConf parses them with
# std::stod. The driver's settings, then the joint <-> motor conversion.
DRIVER_PARAMS: tuple[tuple[str, str, float | None], ...] = (
    ("kp", "KP", None), ("kd", "KD", None), ("ki", "KI", 0.0), ("ilimit", "ilimit", 0.0),
    ("iratelimit", "iratelimit", 0.0), ("max_position_slip", "max_position_slip", 0.0),
    ("max_velocity_slip", "max_velocity_slip", 0.0),
    ("enable_motor_temperature", "enable_motor_temperature", 0.0),
)
CONVERSION_PARAMS: tuple[tuple[str, str, float | None], ...] = (
    ("transmission", "actuator_trasmission", None), ("position_offset", "position_offset", 0.0),
)
MOTOR_PARAMS = DRIVER_PARAMS + CONVERSION_PARAMS
REQUIRED_MOTOR_KEYS = ("id", "bus", "transmission", "kp", "kd")

# Motor resolutions: description key -> (plugin param, exported state interface, default
# when claimed). The defaults are the plugin README's example configuration.
MOTOR_RESOLUTIONS: tuple[tuple[str, str, str, int], ...] = (
    ("position", "position_res", "position", 64),
    ("velocity", "velocity_res", "velocity", 64),
    ("torque", "torque_res", "effort", 64),
    ("q_current", "q_current_res", "q_current", 8),
    ("d_current", "d_current_res", "d_current", 8),
    ("abs_position", "abs_position_res", "abs_position", 8),
    ("power", "power_res", "power", 8),
    ("motor_temperature", "motor_temperature_res", "motor_temperature", 8),
    ("voltage", "voltage_res", "voltage", 8),
    ("temperature", "temperature_res", "temperature", 8),
)
SECOND_ENCODER_RESOLUTIONS: tuple[tuple[str, str, str, int], ...] = (
    ("second_encoder_position", "second_encoder_position_res", "position", 64),
    ("second_encoder_velocity", "second_encoder_velocity_res", "velocity", 64),
)
# Distributor resolutions (PDQueryFormatInfo): key = param = exported state interface.
# `switch_state`, `lock_time` and `boot_time` are parsed into the same field as `state`
# (elem_info_parsers.hpp), so writing them could overwrite it: they are never written.
DISTRIBUTOR_RESOLUTIONS: tuple[tuple[str, int], ...] = (
    ("voltage", 64), ("current", 64), ("temperature", 64), ("energy", 64), ("state", 64))


@dataclass(frozen=True)
class MotorLimits:
    """Driver limits at the joint; 0 = the plugin's "no limit" (nan in moteus)."""

    min_position: float
    max_position: float
    max_velocity: float
    max_effort: float | None  # None: neither given nor in the URDF


@dataclass(frozen=True)
class MotorSettings:
    """One motor's hardware settings: defaults, its own entry and the URDF merged."""

    joint: str
    id: int | None
    bus: int | None
    values: Mapping[str, float | None]  # MOTOR_PARAMS keys -> value (None: required, absent)
    limits: MotorLimits
    second_encoder: bool  # listed in second_encoder_joints
    second_encoder_source: int  # -1: none
    second_encoder_transmission: float  # 0: none
    resolutions: Mapping[str, int]  # plugin param -> bits, every one of the plugin's
    given: tuple[str, ...]  # description keys set for this motor (own entry or defaults)

    def missing(self) -> tuple[str, ...]:
        """Required keys still absent (the pi3hat profile needs them all)."""
        absent = [k for k in ("id", "bus") if getattr(self, k) is None]
        absent += [k for k in REQUIRED_MOTOR_KEYS[2:] if self.values.get(k) is None]
        return tuple(absent)


@dataclass(frozen=True)
class DistributorSettings:
    name: str
    id: int | None
    bus: int
    resolutions: Mapping[str, int]  # param -> bits


@dataclass(frozen=True)
class Claim:
    """One interface the controller claims."""

    component: str
    interface: str
    command: bool
    kind: str  # joint | second_encoder | distributor | system
    joint: str = ""  # the motor joint (joint and second_encoder claims)

    @property
    def full(self) -> str:
        return f"{self.component}/{self.interface}"


@dataclass(frozen=True)
class Motor:
    """What the claims depend on: a motor joint, wheel or not, with a second encoder or not."""

    name: str
    wheel: bool
    second_encoder: bool


def _every(kind: str, command: bool, interface: str, wheel: bool) -> bool:
    return True


def claims(iset: InterfaceSet, motors: tuple[Motor, ...], distributors: tuple[str, ...],
           keep: Keep = _every) -> tuple[Claim, ...]:
    """The interfaces of `iset` that `keep` claims, in the adapter's order: commands per
    motor; then states per motor, second encoders, distributors and the system."""
    out = [Claim(m.name, c, True, "joint", m.name) for m in motors
           for c in (iset.wheel_commands if m.wheel else iset.joint_commands)
           if keep("joint", True, c, m.wheel)]
    out += [Claim(m.name, s, False, "joint", m.name) for m in motors for s in iset.motor_states
            if keep("joint", False, s, m.wheel)]
    out += [Claim(f"{m.name}_second_encoder", s, False, "second_encoder", m.name)
            for m in motors if m.second_encoder for s in iset.second_encoder_states
            if keep("second_encoder", False, s, m.wheel)]
    out += [Claim(d, s, False, "distributor") for d in distributors
            for s in iset.distributor_states if keep("distributor", False, s, False)]
    out += [Claim(iset.system, s, False, "system") for s in iset.system_states
            if keep("system", False, s, False)]
    return tuple(out)


def unprovided(profile: Profile, claimed: tuple[Claim, ...]) -> tuple[Claim, ...]:
    """The claims a profile's plugin cannot export (() when it exports what the tag lists)."""
    if profile.joint_commands is None or profile.joint_states is None:
        return ()
    return tuple(c for c in claimed if c.kind != "joint" or c.interface not in (
        profile.joint_commands if c.command else profile.joint_states))


def interface_set(data: Mapping[str, Any]) -> InterfaceSet:
    """The interface set of a schema-valid, defaulted `hardware` section."""
    name = data.get("interfaces") or PROFILES[data["profile"]].default_interfaces
    return INTERFACE_SETS[name]


def merged(data: Mapping[str, Any], joint: str) -> dict[str, Any]:
    """motor_defaults overlaid with the joint's own entry (nested mappings key by key)."""
    out: dict[str, Any] = {}
    for source in (data.get("motor_defaults") or {}, (data.get("motors") or {}).get(joint)
                   or {}):
        for key, value in source.items():
            if isinstance(value, dict):
                out[key] = {**out.get(key, {}), **value}
            else:
                out[key] = value
    return out


def _urdf_limits(fact: JointFact | None) -> tuple[float, float, float, float | None]:
    """(lower, upper, velocity, effort) of the URDF, 0 where the URDF gives none."""
    lim = fact.limits if fact else None
    bounded = fact is not None and fact.bounded
    lower = float(lim.lower) if bounded and lim and lim.lower is not None else 0.0
    upper = float(lim.upper) if bounded and lim and lim.upper is not None else 0.0
    velocity = float(lim.velocity) if lim and lim.velocity else 0.0
    effort = float(lim.effort) if lim and lim.effort else None
    return lower, upper, velocity, effort


def motor_settings(data: Mapping[str, Any], joint: str, fact: JointFact | None,
                   second_encoder: bool, claimed: set[str],
                   claimed_second: set[str]) -> MotorSettings:
    """The settings of `joint`; `claimed` are its state interfaces the controller claims,
    `claimed_second` those of its second encoder."""
    cfg = merged(data, joint)
    values: dict[str, float | None] = {}
    for key, _, default in MOTOR_PARAMS:
        value = cfg.get(key, default)
        values[key] = None if value is None else float(value)
    lower, upper, velocity, effort = _urdf_limits(fact)
    lim = cfg.get("limits", {})
    given_effort = lim.get("max_effort")
    limits = MotorLimits(float(lim.get("min_position", lower)),
                         float(lim.get("max_position", upper)),
                         float(lim.get("max_velocity", velocity)),
                         float(given_effort) if given_effort is not None else effort)
    enc = cfg.get("second_encoder", {}) if second_encoder else {}
    res = cfg.get("resolutions", {})
    resolutions = {param: int(res.get(key, bits if state in claimed else 0))
                   for key, param, state, bits in MOTOR_RESOLUTIONS}
    resolutions |= {param: int(res.get(key, bits if state in claimed_second else 0))
                    for key, param, state, bits in SECOND_ENCODER_RESOLUTIONS}
    given = set(cfg) | {f"limits.{k}" for k in lim}
    return MotorSettings(joint, cfg.get("id"), cfg.get("bus"), values, limits, second_encoder,
                         int(enc.get("source", -1)), float(enc.get("transmission", 0.0)),
                         resolutions, tuple(sorted(given)))


def distributor_settings(data: Mapping[str, Any], name: str,
                         claimed: set[str]) -> DistributorSettings:
    cfg = (data.get("distributors") or {}).get(name) or {}
    res = cfg.get("resolutions", {})
    return DistributorSettings(name, cfg.get("id"), int(cfg.get("bus", DISTRIBUTOR_BUS)),
                               {key: int(res.get(key, bits if key in claimed else 0))
                                for key, bits in DISTRIBUTOR_RESOLUTIONS})


def distributor_link(name: str) -> str:
    """The link of the joint the generated macro adds for a distributor."""
    return f"{name}_link"


def motor_params(m: MotorSettings) -> tuple[tuple[str, str], ...]:
    """Every per-joint <param> of a motor, in the plugin README's order, each written
    explicitly: the plugin parses all motors with one parser object, so a value left out
    would be carried over from the motor before."""
    v = m.values

    def num(value: float | None) -> str:
        assert value is not None and math.isfinite(value)
        return repr(float(value))

    out = [("type", "motor"), ("id", str(m.id)), ("bus", str(m.bus)),
           ("second_encoder_source", str(m.second_encoder_source))]
    out += [(param, num(v[key]) if key != "enable_motor_temperature" else
             str(int(bool(v[key])))) for key, param, _ in DRIVER_PARAMS]
    out += [("min_pos_limit", num(m.limits.min_position)),
            ("max_pos_limit", num(m.limits.max_position)),
            ("max_velocity", num(m.limits.max_velocity)),
            ("max_effort", num(m.limits.max_effort))]
    out += [(param, num(v[key])) for key, param, _ in CONVERSION_PARAMS]
    out += [("second_encoder_trasmission", num(m.second_encoder_transmission))]
    out += [(param, str(bits)) for param, bits in m.resolutions.items()]
    return tuple(out)


def distributor_params(d: DistributorSettings) -> tuple[tuple[str, str], ...]:
    return (("type", "power_dist"), ("id", str(d.id)), ("bus", str(d.bus)),
            *((param, str(bits)) for param, bits in d.resolutions.items()))


def motor_exports(m: MotorSettings) -> tuple[tuple[str, str], ...]:
    """(component, interface) of every state interface the plugin exports for this motor:
    one per non-zero resolution (ExportSttInt), then package_loss (always)."""
    out = [(m.joint, state) for _, param, state, _ in MOTOR_RESOLUTIONS
           if m.resolutions[param]]
    if m.second_encoder_source >= 0:
        out += [(f"{m.joint}_second_encoder", state)
                for _, param, state, _ in SECOND_ENCODER_RESOLUTIONS if m.resolutions[param]]
    return (*out, (m.joint, "package_loss"))


def distributor_exports(d: DistributorSettings) -> tuple[tuple[str, str], ...]:
    return (*((d.name, key) for key, bits in d.resolutions.items() if bits),
            (d.name, "package_loss"))


def pi3hat_hardware_params(section: Mapping[str, Any]) -> tuple[tuple[str, str], ...]:
    """The <hardware> params of the pi3hat profile, as the plugin parses them (std::stoi /
    std::stod: booleans are 0/1), in the plugin's order."""
    out = []
    for name in PI3HAT_HARDWARE_PARAMS:
        if name in section:
            value = section[name]
            out.append((name, str(int(value)) if isinstance(value, bool | int) else
                        repr(float(value))))
    return tuple(out)


@dataclass(frozen=True)
class Table:
    """The motor table of a description: settings of every motor and distributor."""

    iset: InterfaceSet
    motors: tuple[MotorSettings, ...]
    distributors: tuple[DistributorSettings, ...]


def table(hw: Mapping[str, Any], motors: tuple[Motor, ...], distributors: tuple[str, ...],
          joints: Mapping[str, JointFact]) -> Table:
    """The settings of every motor and distributor, from a schema-valid, defaulted
    `hardware` section and the URDF joints."""
    iset = interface_set(hw)
    claimed = claims(iset, motors, distributors)
    states: dict[str, set[str]] = {}
    for c in claimed:
        if not c.command:
            states.setdefault(c.component, set()).add(c.interface)
    return Table(
        iset,
        tuple(motor_settings(hw, m.name, joints.get(m.name), m.second_encoder,
                             states.get(m.name, set()),
                             states.get(f"{m.name}_second_encoder", set())) for m in motors),
        tuple(distributor_settings(hw, d, states.get(d, set())) for d in distributors))
