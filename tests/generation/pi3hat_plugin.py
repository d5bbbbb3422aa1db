"""The real Mulinex hardware interface's on_init and interface exports, re-enacted from its
source as data, to check a generated <ros2_control> tag against it.

Source: CentroEPiaggio/Pi3hat_robotic_systems, package pi3hat_hw_interface, branch main,
commit 297f2a1af483fbda09e8ed4ca377d77c9656b697 (2025-12-19). Files and what each rule
below comes from:

- moteus_pi3hat_interface.xml: the pluginlib name.
- src/moteus_pi3hat_interface.cpp, MoteusPi3Hat_Interface::on_init: every <joint> has a
  `type` (motor | power_dist); motors need `bus`, `id`, `second_encoder_source` (std::stoi
  of parameters.at(...)); distributors `bus`, `id`; the hardware params and each joint's
  params go through one parser object per kind (so values carry over between motors).
  export_state_interfaces: "Pi3Hat/validity_loss", "Pi3Hat/cycle_duration" (hard-coded),
  then per motor ExportSttInt + <joint>/package_loss, per distributor likewise.
- include/pi3hat_hw_interface/elem_info_parsers.hpp: Pi3hatConfInfo (closed set of
  hardware params, any other name throws), get_servo_map (an id -> bus map over every joint:
  a repeated id throws), QueryFormatInfo (resolutions 0/8/16/32/64; the extras are only
  taken when non-zero, second-encoder ones only with a source), ActuatorConf (std::stod of
  each known param; unknown names ignored), PDQueryFormatInfo (distributor resolutions;
  state/switch_state/lock_time/boot_time all write the `state` field).
- include/pi3hat_hw_interface/actuator_manager.hpp, src/actuator_manager.cpp: which state
  interface each resolution exports, the five command interfaces of a motor, the
  distributor's bus-5 check (SetDistributorParam throws), the divisions by
  actuator_transmission, the feed-forward torque clamped to max_effort, the second encoder
  read only with second_encoder_trasmission > 0.

Not a mock of the plugin's behaviour on hardware: only what on_init and the exports decide
from the tag, which is all a tag can get wrong.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

PLUGIN = "pi3hat_hw_interface/MoteusPi3Hat_Interface"
SYSTEM = "Pi3Hat"
SYSTEM_STATES = ("validity_loss", "cycle_duration")
MOTOR_COMMANDS = ("position", "velocity", "effort", "kp_scale_value", "kd_scale_value")

# Pi3hatConfInfo: name -> how it is parsed (std::stoi or std::stod)
HARDWARE_PARAMS = {"timeout_ns": "int", "min_tx_wait_ns": "int", "rx_baseline_wait_ns": "int",
                   "rx_extra_wait_ns": "int", "CPU_affinity": "int", "request_attitude": "int",
                   "mounting_deg_roll": "float", "mounting_deg_pitch": "float",
                   "mounting_deg_yaw": "float", "attitude_hz": "int"}
# ActuatorConf (std::stod each); the struct's defaults when never set
ACTUATOR_PARAMS = {"KP": 0.0, "KD": 0.0, "KI": 0.0, "ilimit": 0.0, "iratelimit": 0.0,
                   "max_position_slip": 0.0, "max_velocity_slip": 0.0,
                   "enable_motor_temperature": 0.0, "min_pos_limit": 0.0, "max_pos_limit": 0.0,
                   "max_velocity": 0.0, "max_effort": 0.0, "actuator_trasmission": 0.0,
                   "position_offset": 0.0, "second_encoder_trasmission": 0.0}
# QueryFormatInfo base params -> the state interface ExportSttInt exports when non-zero
QUERY_BASE = {"position_res": "position", "velocity_res": "velocity", "torque_res": "effort",
              "q_current_res": "q_current", "d_current_res": "d_current",
              "abs_position_res": "abs_position", "power_res": "power",
              "motor_temperature_res": "motor_temperature", "voltage_res": "voltage",
              "temperature_res": "temperature"}
# extras -> (component suffix, interface); only set when non-zero (never reset to 0)
QUERY_EXTRA = {"position_error_res": ("_error", "position"),
               "velocity_error_res": ("_error", "velocity"),
               "torque_error_res": ("_error", "effort"),
               "second_encoder_position_res": ("_second_encoder", "position"),
               "second_encoder_velocity_res": ("_second_encoder", "velocity")}
# PDQueryFormatInfo: param -> field (the extras all land in `state`)
DISTRIBUTOR_PARAMS = {"voltage": "voltage", "current": "current", "temperature": "temperature",
                      "energy": "energy", "state": "state", "switch_state": "state",
                      "lock_time": "state", "boot_time": "state"}
DISTRIBUTOR_EXPORTS = ("state", "lock_time", "boot_time", "voltage", "current", "temperature",
                       "energy")  # Distributor_Manager::ExportSttInt order
RESOLUTIONS = (0, 8, 16, 32, 64)
DISTRIBUTOR_BUS = 5


class Refused(Exception):
    """on_init returns FAILURE (or throws) for this tag."""


def _int(text: str, what: str) -> int:
    """std::stoi: leading integer of the text (the rest is ignored), else it throws."""
    found = re.match(r"\s*[+-]?\d+", text)
    if not found:
        raise Refused(f"{what}: std::stoi({text!r}) throws")
    return int(found.group(0))


def _float(text: str, what: str) -> float:
    found = re.match(r"\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|\s*[+-]?(inf|nan)", text,
                     flags=re.IGNORECASE)
    if not found:
        raise Refused(f"{what}: std::stod({text!r}) throws")
    return float(found.group(0))


def _resolution(text: str, what: str) -> int:
    value = _int(text, what)
    if value not in RESOLUTIONS:
        raise Refused(f"{what}: resolution {value} is not one of [0,8,16,32,64]")
    return value


@dataclass
class Motor:
    name: str
    id: int
    bus: int
    source: int
    options: dict[str, float]
    query: dict[str, int]


@dataclass
class Distributor:
    name: str
    id: int
    bus: int
    query: dict[str, int]


@dataclass
class Loaded:
    """What on_init configured and the exports that follow from it."""

    motors: list[Motor] = field(default_factory=list)
    distributors: list[Distributor] = field(default_factory=list)
    hardware: dict[str, str] = field(default_factory=dict)

    def state_interfaces(self) -> list[str]:
        out = [f"{SYSTEM}/{s}" for s in SYSTEM_STATES]
        for m in self.motors:
            out += [f"{m.name}/{i}" for p, i in QUERY_BASE.items() if m.query.get(p, 0)]
            for p, (suffix, i) in QUERY_EXTRA.items():
                second = suffix == "_second_encoder"
                if m.query.get(p, 0) and (not second or m.source != -1):
                    out.append(f"{m.name}{suffix}/{i}")
            out.append(f"{m.name}/package_loss")
        for d in self.distributors:
            out += [f"{d.name}/{i}" for i in DISTRIBUTOR_EXPORTS if d.query.get(i, 0)]
            out.append(f"{d.name}/package_loss")
        return out

    def command_interfaces(self) -> list[str]:
        return [f"{m.name}/{c}" for m in self.motors for c in MOTOR_COMMANDS]


def params(element: ET.Element) -> dict[str, str]:
    """A component's <param>s as ros2_control's parser gives them (name -> stripped text)."""
    return {p.attrib["name"].strip(): (p.text or "").strip() for p in element.findall("param")}


def on_init(system: ET.Element) -> Loaded:
    """What MoteusPi3Hat_Interface::on_init does with a <ros2_control> element; Refused when
    it fails."""
    hardware = system.find("hardware")
    if hardware is None or (hardware.findtext("plugin") or "").strip() != PLUGIN:
        raise Refused("not the pi3hat plugin")
    loaded = Loaded(hardware=params(hardware))
    for name, value in loaded.hardware.items():
        kind = HARDWARE_PARAMS.get(name)
        if kind is None:
            raise Refused(f"hardware param {name}: \"The param {name} do not exist\"")
        (_int if kind == "int" else _float)(value, name)
    joints = system.findall("joint")
    ids: set[int] = set()
    for joint in joints:  # Pi3hatConfInfo::get_servo_map, over every joint
        p = params(joint)
        if "id" not in p or "bus" not in p:
            raise Refused(f"Parsing jnt {joint.attrib['name']} ID throw")
        ident = _int(p["id"], "id")
        if ident in ids:
            raise Refused("Error, motors id are not unique")
        ids.add(ident)
        _int(p["bus"], "bus")
    kinds = {}
    for joint in joints:
        kind = params(joint).get("type")
        if kind not in ("motor", "power_dist"):
            raise Refused(f"joint {joint.attrib['name']} type is not valid ({kind!r})")
        kinds[joint.attrib["name"]] = kind
    options = dict(ACTUATOR_PARAMS)  # one ActuatorConf object: values carry over
    query: dict[str, int] = {}  # one QueryFormatInfo object
    for joint in (j for j in joints if kinds[j.attrib["name"]] == "motor"):
        name, p = joint.attrib["name"], params(joint)
        for key in ("bus", "id", "second_encoder_source"):
            if key not in p:
                raise Refused(f"Parsing jnt {name} BUS&ID throw: {key}")
        source = _int(p["second_encoder_source"], "second_encoder_source")
        for key in ACTUATOR_PARAMS:
            if key in p:
                options[key] = _float(p[key], f"{name}.{key}")
        for key in QUERY_BASE:
            if key in p:
                query[key] = _resolution(p[key], f"{name}.{key}")
        for key in QUERY_EXTRA:
            if key in p and _int(p[key], key) != 0:
                second = key.startswith("second_encoder")
                if not second or source in (0, 1, 2):
                    query[key] = _resolution(p[key], f"{name}.{key}")
        if options["second_encoder_trasmission"] < 0:
            raise Refused(f"{name}: Second encoder transmission must be greater than zero")
        loaded.motors.append(Motor(name, _int(p["id"], "id"), _int(p["bus"], "bus"),
                                   source if source in (0, 1, 2) else -1, dict(options),
                                   dict(query)))
    dist_query: dict[str, int] = {}  # one PDQueryFormatInfo object
    for joint in (j for j in joints if kinds[j.attrib["name"]] == "power_dist"):
        name, p = joint.attrib["name"], params(joint)
        bus = _int(p["bus"], "bus")
        for key, target in DISTRIBUTOR_PARAMS.items():
            if key in p:
                dist_query[target] = _resolution(str(int(_float(p[key], key))), f"{name}.{key}")
        if bus != DISTRIBUTOR_BUS:
            raise Refused(f"{name}: The distributor have to stay on bus 5")
        loaded.distributors.append(Distributor(name, _int(p["id"], "id"), bus, dict(dist_query)))
    return loaded
