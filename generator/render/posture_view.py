"""What the templates see of the named postures (and of the safety supervisor, which moves the
joints the same way): per posture its service, segments, targets and the C++ tables, as
literals. Part of the view stage (view.py composes it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from generator.base.literals import cpp_double, yaml_double
from generator.model.features import Features
from generator.model.robot import Posture, Robot

PROFILES = {"cosine": "kCosine", "quintic": "kQuintic"}


@dataclass(frozen=True)
class TargetView:
    joint: str
    index: int  # joint index (among the non-wheel joints)
    cpp: str
    yaml: str
    lower: str  # YAML literals of the URDF limits, "" when unbounded
    upper: str


@dataclass(frozen=True)
class SegmentView:
    index: int
    param: str  # ROS name of the segment: <posture> or <posture>_waypoint_<k>
    duration: str  # YAML/C++ literal [s]
    targets: tuple[TargetView, ...]  # the joints it moves, in joint order


@dataclass(frozen=True)
class PostureView:
    index: int
    name: str
    camel: str  # the name in CamelCase (test names)
    service: str
    profile: str
    profile_enum: str
    lock_wheels: bool
    end_kp_scale: str
    end_kd_scale: str
    segments: tuple[SegmentView, ...]
    # C++ tables padded to max_segments: durations, targets and moved joints per segment
    durations: tuple[str, ...]
    segment_targets: tuple[tuple[str, ...], ...]
    segment_moves: tuple[tuple[bool, ...], ...]
    final: tuple[tuple[str, str], ...]  # (joint, YAML literal) where each moved joint ends


@dataclass(frozen=True)
class SafetyView:
    enabled: bool
    temp_warning_threshold: str
    temp_critical_threshold: str
    temp_recovery_hysteresis: str
    battery_min_voltage: str
    volt_recovery_hysteresis: str
    ema_window_samples: int
    strategy: str
    damping_duration: str
    heartbeat_timeout: str
    heartbeat: bool  # a heartbeat is watched (timeout > 0)
    heartbeat_topic: str
    default_config: tuple[TargetView, ...]  # every joint
    measures_temperature: bool  # the claimed interfaces include motor temperatures
    measures_voltage: bool  # ... and distributor voltages


def limits_literals(robot: Robot, joint: str) -> tuple[str, str]:
    """YAML literals of the URDF position limits of `joint`, ("", "") when unbounded."""
    fact = robot.facts.joints[joint]
    lim = fact.limits
    if not fact.bounded or lim is None or lim.lower is None or lim.upper is None:
        return "", ""
    if not (math.isfinite(lim.lower) and math.isfinite(lim.upper)):
        return "", ""
    return yaml_double(float(lim.lower)), yaml_double(float(lim.upper))


def _target(robot: Robot, joint: str, q: float) -> TargetView:
    lower, upper = limits_literals(robot, joint)
    return TargetView(joint, robot.joints.index(joint), cpp_double(q), yaml_double(q), lower,
                      upper)


def _param(posture: Posture, k: int) -> str:
    last = k == len(posture.segments) - 1
    return posture.name if last else f"{posture.name}_waypoint_{k + 1}"


def posture_view(robot: Robot, posture: Posture, index: int, max_segments: int) -> PostureView:
    joints = robot.joints
    segments = tuple(
        SegmentView(k, _param(posture, k), yaml_double(s.duration),
                    tuple(_target(robot, j, s.targets[j]) for j in joints if j in s.targets))
        for k, s in enumerate(posture.segments))
    pad = max_segments - len(posture.segments)
    moved = [j for j in joints if any(j in s.targets for s in posture.segments)]
    final = posture.final(joints, {})
    return PostureView(
        index, posture.name, "".join(w.capitalize() for w in posture.name.split("_")),
        posture.service, posture.profile, PROFILES[posture.profile],
        posture.lock_wheels, yaml_double(posture.end_kp_scale), yaml_double(posture.end_kd_scale),
        segments,
        tuple(s.duration for s in segments) + ("0.0",) * pad,
        tuple(tuple(cpp_double(s.targets.get(j, 0.0)) for j in joints)
              for s in posture.segments) + (("0.0",) * len(joints),) * pad,
        tuple(tuple(j in s.targets for j in joints) for s in posture.segments)
        + ((False,) * len(joints),) * pad,
        tuple((j, yaml_double(final[j])) for j in moved))


def postures_view(robot: Robot) -> tuple[tuple[PostureView, ...], int]:
    """The postures in description order and the most segments of any of them."""
    if not robot.joints:
        return (), 1
    most = max((len(p.segments) for p in robot.postures), default=1)
    return tuple(posture_view(robot, p, i, most) for i, p in enumerate(robot.postures)), most


def safety_view(robot: Robot, f: Features) -> SafetyView | None:
    """The supervisor's settings as literals; None when the robot has no supervisor."""
    s = robot.safety
    if not f.safety:
        return None
    measured = f.telemetry
    return SafetyView(
        s.enabled, yaml_double(s.temp_warning_threshold), yaml_double(s.temp_critical_threshold),
        yaml_double(s.temp_recovery_hysteresis), yaml_double(s.battery_min_voltage),
        yaml_double(s.volt_recovery_hysteresis), s.ema_window_samples, s.critical_strategy,
        yaml_double(s.damping_duration),
        yaml_double(s.heartbeat_timeout), s.heartbeat_timeout > 0, s.heartbeat_topic,
        tuple(_target(robot, j, s.default_config[j]) for j in robot.joints),
        measured, measured and bool(robot.distributors))
