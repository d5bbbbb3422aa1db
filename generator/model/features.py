"""What a robot's controller has: every feature decided once, from the description.

Templates, the output plan and the generated `core/features.hpp` read only this object;
nothing downstream restates a condition. The ROS packages a feature needs follow from the
endpoints it enables (generator/model/endpoints.py).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from generator.model.robot import Robot, Wheels


@dataclass(frozen=True)
class Features:
    twist: bool  # the wheels follow a base twist through an IK (and report odometry)
    wheels: bool  # the robot has wheels: direct wheel commands
    wheel_modes: bool  # ik and direct wheel modes (wheels with an IK)
    lateral: bool  # the drive has a lateral axis (vy is commandable)
    motion_limits: bool  # the twist's rate and jerk are limited per axis (wheels.motion_limits)
    track_width: bool  # the drive's geometry is a track width (two sides)
    driveshaft: bool  # the drive's geometry is a driveshaft rectangle and a roller angle
    joints: bool  # the robot has joints: joint references
    postures: bool  # posture transitions (the TRANSITION mode)
    posture_kinematics: bool  # the IK follows the measured leg posture, J(q)
    safety: bool  # the safety supervisor
    safety_strategy: bool  # its critical strategy moves the joints (damping, default_config)
    trajectory: bool  # joint trajectories (postures or the critical strategy)
    holds_wheels: bool  # something holds the wheels at velocity 0 (TRANSITION or DAMPING)
    wheel_lock: bool  # ... and there are wheels to lock where they stood
    sim: bool  # the sim interface set (effort-driven joints)
    telemetry: bool  # the hardware's motor and distributor telemetry (not sim)
    plain_twist: bool  # ~/twist_cmd is a geometry_msgs/Twist (omni_controller's)
    stamped_twist: bool  # ... a geometry_msgs/TwistStamped, its stamp's age checked
    odometry: bool  # ~/odom is published
    twist_odometry: bool  # ... as today's geometry_msgs/TwistStamped body twist
    pose_odometry: bool  # ... as nav_msgs/Odometry: the pose integrated on SE(2), covariances
    odom_tf: bool  # ... and the odom -> base transform on /tf
    performance: bool  # ~/performance is published
    distributor_states: bool  # ~/distributors_state is published
    chainable: bool  # a ChainableControllerInterface: reference interfaces, chained mode

    def enabled(self) -> tuple[str, ...]:
        return tuple(f.name for f in fields(self) if getattr(self, f.name))

    @property
    def constants(self) -> tuple[tuple[str, bool], ...]:
        """(C++ constant name, value) of every feature, for core/features.hpp."""
        return tuple(("k" + f.name.title().replace("_", ""), getattr(self, f.name))
                     for f in fields(self))


def drive_features(wheels: Wheels) -> tuple[bool, bool, bool, bool]:
    """(twist, lateral, track_width, driveshaft) of the drive, from its class in the
    registry."""
    drive = wheels.type
    if drive is None:
        return (False, False, False, False)
    return (True, drive.holonomic, "track_width" in drive.keys, "driveshaft" in drive.keys)


def features(robot: Robot) -> Features:
    twist, lateral, track_width, driveshaft = drive_features(robot.wheels)
    wheels, joints = bool(robot.wheels.wheels), bool(robot.joints)
    postures = joints and bool(robot.postures)
    safety = robot.safety.enabled
    strategy = safety and joints
    holds = postures or strategy
    sim = robot.hardware.sim
    odometry = robot.publish.odometry and twist
    pose = odometry and robot.publish.pose
    return Features(
        twist=twist, wheels=wheels, wheel_modes=twist and wheels, lateral=lateral,
        motion_limits=twist and robot.wheels.motion_limits.declared,
        track_width=track_width, driveshaft=driveshaft, joints=joints, postures=postures,
        posture_kinematics=twist and joints and robot.wheels.kinematics == "posture",
        safety=safety, safety_strategy=strategy, trajectory=joints and holds,
        holds_wheels=holds, wheel_lock=wheels and holds, sim=sim, telemetry=not sim,
        plain_twist=twist and not robot.command.twist_stamped,
        stamped_twist=twist and robot.command.twist_stamped,
        odometry=odometry, twist_odometry=odometry and not pose, pose_odometry=pose,
        odom_tf=pose and robot.odometry.enable_odom_tf,
        performance=robot.publish.performance and not sim,
        distributor_states=bool(robot.distributors) and not sim,
        chainable=robot.command.chainable and (twist or joints),
    )
