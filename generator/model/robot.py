"""Stage 3 — model: one frozen, typed description of a robot, the only input of later stages.

Built from schema-valid, defaulted data that passed the semantic checks, plus the facts
read from the URDF. Nothing here validates; everything here is already known to be valid.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from generator.model import drives, endpoints, hardware
from generator.model.drives import DriveGeometry
from generator.model.motion_limits import MotionLimits, motion_limits
from generator.model.wheel_saturation import WheelSaturation, wheel_saturation
from generator.source.load import SourceDoc
from generator.source.urdf import JointFact, UrdfFacts


@dataclass(frozen=True)
class UrdfSource:
    file: Path
    args: Mapping[str, str]
    packages: Mapping[str, Path]
    base_link: str


@dataclass(frozen=True)
class Ros:
    distro: str
    controller_name: str
    update_rate: int
    messages_package: str


@dataclass(frozen=True)
class Hardware:
    """What drives the joints (generator/model/hardware.py holds the profiles and their rules)."""

    profile: str  # pi3hat | gazebo | mock | custom
    interfaces: str  # the interface set the controller claims: pi3hat | sim
    system_name: str  # the <ros2_control> tag's name
    plugin: str  # the profile's pluginlib name for the target distro
    parameters: tuple[tuple[str, str], ...]  # the profile's <hardware> params
    mock_parameters: tuple[tuple[str, str], ...]  # GenericSystem's, for the mock variant
    motors: tuple[hardware.MotorSettings, ...]  # one per motor joint, in motor order
    distributors: tuple[hardware.DistributorSettings, ...]
    gazebo: hardware.GazeboPlugin | None  # the Gazebo system plugin (gazebo profile)
    sim_kp: float
    sim_kd: float

    @property
    def sim(self) -> bool:
        """The joints use the sim interface set (wheels velocity, joints effort)."""
        return hardware.INTERFACE_SETS[self.interfaces].sim


@dataclass(frozen=True)
class Wheel:
    position: str  # one of the drive's positions (generator/model/drives.py)
    joint: str
    left: bool  # on the +y side of the base


@dataclass(frozen=True)
class TwistLimits:
    x: float
    y: float
    z: float


@dataclass(frozen=True)
class TwistFilter:
    enabled: bool
    cutoff_frequency: float  # [Hz]


@dataclass(frozen=True)
class Wheels:
    drive: str  # a name of generator/model/drives.py's registry, or none
    wheels: tuple[Wheel, ...]  # in the drive's position order, each position's joints in order
    radius: float | None  # declared; None = derive from the URDF
    geometry: DriveGeometry | None  # the drive's declared geometry (None: no IK)
    twist_limits: TwistLimits
    nominal_posture: Mapping[str, float]  # as declared; see Robot.nominal_posture
    geometry_tolerance: float  # [m]
    mode: str  # initial wheel mode: ik | direct (always direct without an IK)
    twist_filter: TwistFilter
    angle_tolerance: float = 0.5  # [deg]
    kinematics: str = "fixed"  # fixed | posture (J(q) at the measured leg posture)
    motion_limits: MotionLimits = field(default_factory=MotionLimits)  # none declared: no stage
    saturation: WheelSaturation = field(default_factory=WheelSaturation)  # wheel rate limits

    @property
    def type(self) -> drives.Drive | None:
        """The drive's class in the registry; None without an IK."""
        return drives.drive(self.drive)

    @property
    def has_ik(self) -> bool:
        return self.type is not None

    @property
    def joints(self) -> tuple[str, ...]:
        return tuple(w.joint for w in self.wheels)


@dataclass(frozen=True)
class Segment:
    """One leg of a posture transition: the joints it moves and where to, over a duration."""

    duration: float  # [s], before any stretching for the URDF velocity limits
    targets: Mapping[str, float]  # joint -> position; joints not listed hold


@dataclass(frozen=True)
class Posture:
    """A named target posture reached by its service: waypoints, then the target."""

    name: str
    service: str
    segments: tuple[Segment, ...]  # the waypoints in order, then the final target
    end_kp_scale: float
    end_kd_scale: float
    profile: str  # cosine | quintic
    lock_wheels: bool

    def final(self, joints: tuple[str, ...], start: Mapping[str, float]) -> dict[str, float]:
        """Where every joint of `joints` ends, for a start posture `start` (a joint no
        segment lists stays at its start)."""
        out = {j: start.get(j, 0.0) for j in joints}
        for segment in self.segments:
            out.update({j: q for j, q in segment.targets.items() if j in out})
        return out


@dataclass(frozen=True)
class Safety:
    """The safety supervisor's settings (omni_controller's safety.* parameters)."""

    enabled: bool
    temp_warning_threshold: float
    temp_critical_threshold: float
    temp_recovery_hysteresis: float
    battery_min_voltage: float
    volt_recovery_hysteresis: float
    ema_window_samples: int
    critical_strategy: str  # damping | default_config | stop
    damping_duration: float
    heartbeat_timeout: float  # [s], 0 = no heartbeat
    heartbeat_topic: str
    default_config: Mapping[str, float]  # every joint's default_config target


@dataclass(frozen=True)
class Command:
    input_frequency: float
    best_effort_qos: bool
    deadline_misses_to_inactive: int
    deadline_qos: bool
    joints_reference_timeout: float  # [s]
    wheels_reference_timeout: float  # [s]
    twist_stamped: bool = False  # ~/twist_cmd is a TwistStamped (its stamp's age checked)
    on_stream_loss: str = "inactive"  # inactive (omni_controller) | stop (ros2_controllers)
    chainable: bool = False  # a ChainableControllerInterface exporting reference interfaces


@dataclass(frozen=True)
class Publish:
    odometry: bool  # ~/odom is published (as a twist or a pose)
    performance: bool
    pose: bool = False  # ~/odom is nav_msgs/Odometry (publish.odometry: pose), else TwistStamped
    # publish.rates: (topic key, rate [Hz]; 0 = every cycle) of the rated state topics, in the
    # order of the endpoint table (generator/model/endpoints.py, rated_publishers()).
    rates: tuple[tuple[str, float], ...] = ()

    def rate(self, key: str) -> float:
        return dict(self.rates).get(key, 0.0)


@dataclass(frozen=True)
class Odometry:
    """The pose odometry's settings (the description's odometry section)."""

    source: str = "position"  # position | velocity | open_loop
    wheel_rate_noise: float = 0.05  # [rad/s], one standard deviation per wheel and cycle
    odom_frame_id: str = "odom"
    base_frame_id: str = ""  # "" = urdf.base_link
    tf_frame_prefix: str = ""
    enable_odom_tf: bool = True
    publish_rate: float = 0.0  # [Hz] of ~/odom and /tf; 0 = every cycle (the controller's rate)


@dataclass(frozen=True)
class MotorJoint:
    """A joint the controller commands: every wheel, then every joint, in description order."""

    name: str
    role: str  # wheel | joint
    urdf: JointFact
    second_encoder: bool


@dataclass(frozen=True)
class Robot:
    name: str
    description: str
    source: Path  # absolute path of robot.yaml
    source_label: str  # stable, machine-independent label, e.g. robots/omnicar/robot.yaml
    urdf: UrdfSource
    ros: Ros
    hardware: Hardware
    wheels: Wheels
    joints: tuple[str, ...]
    second_encoder_joints: tuple[str, ...]
    distributors: tuple[str, ...]
    postures: tuple[Posture, ...]  # description order
    command: Command
    safety: Safety
    publish: Publish
    motors: tuple[MotorJoint, ...]
    facts: UrdfFacts = field(repr=False)
    doc: SourceDoc = field(repr=False, compare=False)
    odometry: Odometry = Odometry()

    @property
    def nominal_posture(self) -> dict[str, float]:
        """The joint positions the fixed wheel geometry is evaluated at: the declared
        wheels.nominal_posture over the final targets of the first posture that ends stiff."""
        stiff = next((p for p in self.postures if p.end_kp_scale > 0.0), None)
        base = stiff.final(self.joints, {}) if stiff else {}
        return {**base, **self.wheels.nominal_posture}

    def to_json(self) -> dict[str, Any]:
        """Plain JSON-able data (for `validate --dump-model`)."""
        out: dict[str, Any] = _plain(self)
        out.pop("doc")
        facts = out.pop("facts")
        out["urdf_facts"] = {"root_link": facts["root_link"], "robot_name": facts["robot_name"],
                             "xml_sha256": facts["xml_sha256"],
                             "joints": {m.name: _plain(m.urdf) for m in self.motors}}
        for motor in out["motors"]:
            motor.pop("urdf")
        return out


def _plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


def wheels_from(data: Mapping[str, Any]) -> tuple[Wheel, ...]:
    """The wheel list in IK row order from a schema-valid `wheels.joints` mapping."""
    joints = data.get("joints") or {}
    kind = drives.drive(data.get("drive"))
    if kind and kind.named:  # the description's names and order; the side is the URDF's
        return tuple(Wheel(name, str(joint), False) for name, joint in joints.items())
    order = dict(kind.positions) if kind else {}
    for other in reversed(drives.DRIVES.values()):  # no IK: at any position (sides first)
        order.update({k: v for k, v in other.positions.items() if k not in order})
    out: list[Wheel] = []
    for position, (_, sy) in order.items():
        names = joints.get(position)
        if names is None:
            continue
        for name in [names] if isinstance(names, str) else names:
            out.append(Wheel(position, name, sy > 0))
    return tuple(out)


def hardware_motors(data: Mapping[str, Any]) -> tuple[hardware.Motor, ...]:
    """The motor joints of schema-valid, defaulted `data` as the hardware rows need them:
    every wheel (IK row order), then every joint."""
    second = set(data["second_encoder_joints"])
    wheels = [w.joint for w in wheels_from(data["wheels"])]
    return tuple(hardware.Motor(name, role == "wheel", name in second)
                 for role, names in (("wheel", wheels), ("joint", data["joints"]))
                 for name in names)


def build(data: Mapping[str, Any], doc: SourceDoc, facts: UrdfFacts, source: Path,
          table: tuple[tuple[hardware.Motor, ...], hardware.Table] | None = None) -> Robot:
    """The model of schema-valid, defaulted, semantically checked `data`. `table`: the
    motor table the checks made of these `data` and `facts`, with the motors it is of (taken
    when they are the motors of the model)."""
    base = source.parent
    u, r, h, w = data["urdf"], data["ros"], data["hardware"], data["wheels"]
    joints = tuple(data["joints"])
    wheels = wheels_from(w)
    second = set(data["second_encoder_joints"])
    motors = tuple(
        MotorJoint(name, role, facts.joints[name], name in second)
        for role, names in (("wheel", [x.joint for x in wheels]), ("joint", joints))
        for name in names
    )
    kind = drives.drive(w["drive"])
    return Robot(
        name=data["name"],
        description=data["description"],
        source=source,
        source_label="/".join(source.parts[-3:]),
        urdf=UrdfSource(base / u["file"], dict(u["args"]),
                        {k: base / v for k, v in u["packages"].items()}, u["base_link"]),
        ros=Ros(r["distro"], r["controller_name"], int(r["update_rate"]),
                r["messages"]["package"]),
        hardware=_hardware(h, r["distro"], hardware_motors(data), tuple(data["distributors"]),
                           facts, table),
        wheels=Wheels(
            drive=w["drive"],
            wheels=wheels,
            radius=_opt(w.get("radius")),
            geometry=kind.geometry(w) if kind else None,
            twist_limits=TwistLimits(*(float(w["twist_limits"][k]) for k in "xyz")),
            nominal_posture={k: float(v) for k, v in (w.get("nominal_posture") or {}).items()},
            geometry_tolerance=float(w["geometry_tolerance"]),
            mode=str(w.get("mode", "ik")) if kind else "direct",
            twist_filter=TwistFilter(bool(w.get("twist_filter", {}).get("enabled", False)),
                                     float(w.get("twist_filter", {}).get("cutoff_frequency",
                                                                         1.0))),
            angle_tolerance=float(w["angle_tolerance"]),
            kinematics=str(w.get("kinematics", "fixed")),
            motion_limits=motion_limits(w),
            saturation=wheel_saturation(w),
        ),
        joints=joints,
        second_encoder_joints=tuple(data["second_encoder_joints"]),
        distributors=tuple(data["distributors"]),
        postures=tuple(_posture(n, c) for n, c in data["postures"].items()),
        command=Command(float(data["command"]["input_frequency"]),
                        bool(data["command"]["best_effort_qos"]),
                        int(data["command"]["deadline_misses_to_inactive"]),
                        bool(data["command"]["deadline_qos"]),
                        float(data["command"]["joints_reference_timeout"]),
                        float(data["command"]["wheels_reference_timeout"]),
                        bool(data["command"]["twist_stamped"]),
                        str(data["command"]["on_stream_loss"]),
                        bool(data["command"]["chainable"])),
        safety=_safety(data, facts, joints),
        publish=_publish(data["publish"]),
        odometry=_odometry(data["odometry"]),
        motors=motors,
        facts=facts,
        doc=doc,
    )


def _publish(cfg: Mapping[str, Any]) -> Publish:
    """publish.odometry: true means twist, today's ~/odom."""
    odometry = cfg["odometry"]
    given = cfg.get("rates") or {}
    rates = tuple((e.key, float(given.get(e.key, 0.0))) for e in endpoints.rated_publishers())
    return Publish(odometry is not False, bool(cfg["performance"]), odometry == "pose", rates)


def _odometry(cfg: Mapping[str, Any]) -> Odometry:
    return Odometry(str(cfg["source"]), float(cfg["wheel_rate_noise"]), str(cfg["odom_frame_id"]),
                    str(cfg["base_frame_id"]), str(cfg["tf_frame_prefix"]),
                    bool(cfg["enable_odom_tf"]), float(cfg["publish_rate"]))


def _posture(name: str, cfg: Mapping[str, Any]) -> Posture:
    segments = [*cfg["waypoints"], cfg]
    return Posture(name, str(cfg.get("service", f"{name}_srv")),
                   tuple(Segment(float(s["duration"]), {j: float(q) for j, q in
                                                       s["joints"].items()}) for s in segments),
                   float(cfg["end_kp_scale"]), float(cfg["end_kd_scale"]), str(cfg["profile"]),
                   bool(cfg["lock_wheels"]))


def _safety(data: Mapping[str, Any], facts: UrdfFacts, joints: tuple[str, ...]) -> Safety:
    s = data["safety"]
    rest = data["postures"].get("rest")
    fallback = _posture("rest", rest).final(joints, {}) if rest else {}
    default = {j: float(s["default_config"].get(j, fallback.get(j, _nearest_zero(facts, j))))
               for j in joints}
    return Safety(bool(s["enabled"]), float(s["temp_warning_threshold"]),
                  float(s["temp_critical_threshold"]), float(s["temp_recovery_hysteresis"]),
                  float(s["battery_min_voltage"]), float(s["volt_recovery_hysteresis"]),
                  int(s["ema_window_samples"]), str(s["critical_strategy"]),
                  float(s["damping_duration"]), float(s["heartbeat_timeout"]),
                  str(s["heartbeat_topic"]), default)


def _nearest_zero(facts: UrdfFacts, joint: str) -> float:
    """0 clamped into the URDF limits of `joint`."""
    fact = facts.joints[joint]
    lim = fact.limits
    if not fact.bounded or lim is None or lim.lower is None or lim.upper is None:
        return 0.0
    return min(max(0.0, float(lim.lower)), float(lim.upper))


def _hardware(h: Mapping[str, Any], distro: str, motors: tuple[hardware.Motor, ...],
              distributors: tuple[str, ...], facts: UrdfFacts,
              made: tuple[tuple[hardware.Motor, ...], hardware.Table] | None) -> Hardware:
    profile = hardware.PROFILES[h["profile"]]
    table = made[1] if made is not None and made[0] == motors else \
        hardware.table(h, motors, distributors, facts.joints)
    return Hardware(profile.name, table.iset.name, h["system_name"],
                    profile.plugin(distro, h["custom"].get("plugin", "")),
                    profile.params(h), hardware.mock_params(h), table.motors,
                    table.distributors, profile.gazebo[distro] if profile.gazebo else None,
                    float(h["sim_gains"]["kp"]), float(h["sim_gains"]["kd"]))


def _opt(value: Any) -> float | None:
    return None if value is None else float(value)

