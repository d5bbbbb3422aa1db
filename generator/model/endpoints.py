"""The controller's ROS endpoints, one row each: every topic it publishes or subscribes and
every service it offers, with its message, package dependency, QoS, the feature that enables
it and the core snapshot fields it carries.

Everything that names an endpoint reads this table: the adapter's declarations, creation and
publishing (templates/controller/__pkg__/src/_endpoints.cpp.j2), the snapshot of the state
topics (core/publish_handover.hpp: a topic bit per publisher, a member per carried value, its
rate parameter), the package's dependencies, the
README's interface tables and the validator's reserved service names. Adding a topic is one
row here, plus the fill code of its message in _endpoints.j2 when it carries new content.

The posture services (`~/<posture>_srv`) are named by the description, the heartbeat topic by
a parameter: their rows say so (`name_from`), and their names are not reserved.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:  # features imports the robot, which reads this table's rated topics
    from generator.model.features import Features

Direction = Literal["publisher", "subscription", "service"]

# The robot's messages package (ros.messages.package), which a row names by this placeholder.
MESSAGES = "{messages}"


@dataclass(frozen=True)
class Endpoint:
    key: str  # C++ member stem: <key>_publisher_ / <key>_msg_ / <key>_subscription_
    name: str  # the ROS name, relative to the controller's node ("~/..."); "" if name_from
    direction: Direction
    package: str  # the interface package (MESSAGES: the robot's messages package)
    message: str  # the message or service type within the package
    qos: str  # C++ expression of the QoS ("" for services: the default)
    feature: str  # the Features field that enables it ("" always)
    carries: tuple[str, ...] = ()  # the PublishSnapshot members it is filled from (CARRIED)
    stamped: bool = False  # has a std_msgs/Header stamped with the cycle's time
    switch: str = ""  # the adapter's condition (atomic<bool>s) that turns publishing on at runtime
    name_from: str = ""  # the name is given elsewhere (a parameter, the description)
    # The ROS parameter of its rate [Hz] (0: every cycle); "" for inputs and services.
    rate_parameter: str = ""
    # Only where the distro's interface package ships the type (the adapter includes it under
    # __has_include and creates the endpoint only then): the version that added it.
    since: str = ""

    @property
    def reserved(self) -> bool:
        """A fixed service name a posture service must not take."""
        return self.direction == "service" and not self.name_from

    @property
    def service_name(self) -> str:
        return self.name.removeprefix("~/")


DEFAULT_QOS = "rclcpp::SystemDefaultsQoS()"
STATE = ("position", "velocity", "effort", "current", "temperature",
         "second_encoder_position", "second_encoder_velocity")
COMMANDS = ("position", "velocity", "effort", "kp_scale", "kd_scale")

ENDPOINTS: tuple[Endpoint, ...] = (
    # Inputs.
    # ~/twist_cmd: one of the two (command.twist_stamped).
    Endpoint("twist", "~/twist_cmd", "subscription", "geometry_msgs", "Twist",
             "twist_qos", "plain_twist"),
    Endpoint("twist_stamped", "~/twist_cmd", "subscription", "geometry_msgs", "TwistStamped",
             "twist_qos", "stamped_twist"),
    Endpoint("wheel_command", "~/direct_wheels_cmd", "subscription", MESSAGES, "JointsCommand",
             DEFAULT_QOS, "wheels"),
    Endpoint("reference", "~/joints_reference", "subscription", MESSAGES, "JointsCommand",
             DEFAULT_QOS, "joints"),
    Endpoint("heartbeat", "", "subscription", "std_msgs", "Empty",
             "rclcpp::QoS(rclcpp::KeepLast(1)).best_effort()", "safety",
             name_from="safety.heartbeat_topic"),
    # Outputs: update() hands one PublishSnapshot per cycle (core/publish_handover.hpp) to the
    # publisher thread, which fills and publishes every topic due at its rate.
    Endpoint("joints_state", "~/joints_state", "publisher", MESSAGES, "JointsStates",
             DEFAULT_QOS, "", ("state",), stamped=True,
             rate_parameter="publish_rates.joints_state"),
    Endpoint("joints_command", "~/debug/joints_command", "publisher", MESSAGES, "JointsCommand",
             DEFAULT_QOS, "", ("commands",), stamped=True,
             rate_parameter="publish_rates.joints_command"),
    Endpoint("performance", "~/performance", "publisher", MESSAGES, "PacketPass",
             DEFAULT_QOS, "performance", ("state",), stamped=True, switch="publish_performance_",
             rate_parameter="publish_rates.performance"),
    Endpoint("distributors", "~/distributors_state", "publisher", MESSAGES, "DistributorsState",
             DEFAULT_QOS, "distributor_states", ("state",), stamped=True,
             rate_parameter="publish_rates.distributors"),
    Endpoint("safety_state", "~/safety_state", "publisher", "std_msgs", "UInt8",
             DEFAULT_QOS, "safety", ("safety_state",),
             rate_parameter="publish_rates.safety_state"),
    Endpoint("ill_conditioned", "~/ill_conditioned_cycles", "publisher", "std_msgs", "UInt64",
             DEFAULT_QOS, "posture_kinematics", ("ill_conditioned_cycles",),
             rate_parameter="publish_rates.ill_conditioned"),
    Endpoint("odom", "~/odom", "publisher", "geometry_msgs", "TwistStamped",
             DEFAULT_QOS, "twist_odometry", ("twist_odometry",), stamped=True,
             switch="publish_odometry_", rate_parameter="publish_rates.odom"),
    # The pose odometry and its transform: at odom_publish_rate (0: the controller rate).
    Endpoint("odom_pose", "~/odom", "publisher", "nav_msgs", "Odometry",
             DEFAULT_QOS, "pose_odometry", ("pose_odometry",), stamped=True,
             switch="publish_odometry_", rate_parameter="odom_publish_rate"),
    Endpoint("odom_tf", "/tf", "publisher", "tf2_msgs", "TFMessage",
             DEFAULT_QOS, "odom_tf", ("pose_odometry",), switch="publish_odom_tf_",
             rate_parameter="odom_publish_rate"),
    # The wheel saturation of the last ACTIVE IK cycle (core/wheel_saturation.hpp).
    Endpoint("limited_twist", "~/debug/limited_twist", "publisher", "geometry_msgs",
             "TwistStamped", DEFAULT_QOS, "twist", ("limited_twist",), stamped=True,
             rate_parameter="publish_rates.limited_twist"),
    Endpoint("saturation_scale", "~/debug/saturation_scale", "publisher", "std_msgs", "Float64",
             DEFAULT_QOS, "twist", ("saturation_scale",),
             rate_parameter="publish_rates.saturation_scale"),
    # Services (std_srvs/SetBool): answered from the published state, applied next cycle.
    Endpoint("activate", "~/activate_srv", "service", "std_srvs", "SetBool", "", ""),
    Endpoint("emergency", "~/emergency_srv", "service", "std_srvs", "SetBool", "", ""),
    Endpoint("posture", "", "service", "std_srvs", "SetBool", "", "postures",
             name_from="postures.<name>.service"),
    Endpoint("wheel_mode", "~/set_wheel_mode", "service", "std_srvs", "SetBool", "",
             "wheel_modes"),
    # The odometry's pose from now on (exactly known), applied at the next cycle.
    Endpoint("reset_odometry", "~/reset_odometry", "service", "std_srvs", "Trigger", "",
             "pose_odometry"),
    Endpoint("set_odometry", "~/set_odometry", "service", "control_msgs", "SetOdometry", "",
             "pose_odometry", since="control_msgs 5.8 (Jazzy; Humble's 4.x has none)"),
)


@dataclass(frozen=True)
class Carried:
    """One member of core::PublishSnapshot: what update() copies for the publisher thread."""

    member: str
    cpp_type: str  # within namespace core
    source: str  # the adapter's expression in update() (s: core::State, c: core::Commands)
    doc: str


CARRIED: tuple[Carried, ...] = (
    Carried("state", "State", "s", "the measured state of the cycle"),
    Carried("commands", "Commands", "c", "the commands written in the cycle"),
    Carried("safety_state", "SafetyState", "core_.safety_state()", "the supervisor's state"),
    Carried("ill_conditioned_cycles", "std::uint64_t", "core_.counters().ill_conditioned_cycles",
            "cycles with the wheels stopped by an ill-conditioned J(q)"),
    Carried("twist_odometry", "Twist", "core_.odometry()", "the FK twist of the measured wheels"),
    Carried("pose_odometry", "Odometry", "core_.pose_odometry()",
            "the pose odometry (pose, twist, covariances)"),
    Carried("limited_twist", "Twist", "core_.saturation().twist()",
            "the twist after the wheel saturation"),
    Carried("saturation_scale", "double", "core_.saturation().scale()",
            "the wheel saturation's scale"),
)
CARRIED_BY_MEMBER: dict[str, Carried] = {c.member: c for c in CARRIED}

# The ring of snapshots between update() and the publisher thread (core/publish_handover.hpp):
# the cycles the thread may lag before one is lost, and the backlog at which update() wakes it
# (otherwise the thread wakes on its own once a period, so update() makes no system call).
HANDOVER_SLOTS = 16
HANDOVER_WAKE_BACKLOG = HANDOVER_SLOTS // 2


def carried(publishers: tuple[Endpoint, ...]) -> tuple[Carried, ...]:
    """The snapshot members the given publishers are filled from, in CARRIED order."""
    used = {m for e in publishers for m in e.carries}
    return tuple(c for c in CARRIED if c.member in used)


def rated_publishers() -> tuple[Endpoint, ...]:
    """The publishers whose rate the description sets (publish.rates.<key>)."""
    return tuple(e for e in ENDPOINTS if e.rate_parameter.startswith("publish_rates."))


BY_KEY: dict[str, Endpoint] = {e.key: e for e in ENDPOINTS}


def endpoint(key: str) -> Endpoint:
    return BY_KEY[key]


def reserved_services() -> tuple[str, ...]:
    """Service names of the controller itself, in table order."""
    return tuple(e.service_name for e in ENDPOINTS if e.reserved)


def enabled(features: Features) -> tuple[Endpoint, ...]:
    return tuple(e for e in ENDPOINTS if not e.feature or getattr(features, e.feature))
