"""The controller's ROS endpoints, one row each: every topic it publishes or subscribes and
every service it offers, with its message, package dependency, QoS, the feature that enables
it and the core snapshot fields it carries.

Everything that names an endpoint reads this table: the adapter's declarations, creation and
publishing (templates/controller/__pkg__/_endpoints.j2), the package's dependencies, the
README's interface tables and the validator's reserved service names. Adding a topic is one
row here, plus the fill code of its message in _endpoints.j2 when it carries new content.

The posture services (`~/<posture>_srv`) are named by the description, the heartbeat topic by
a parameter: their rows say so (`name_from`), and their names are not reserved.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from generator.model.features import Features

Direction = Literal["publisher", "subscription", "service"]

# The robot's messages package (ros.messages.package), which a row names by this placeholder.
MESSAGES = "{messages}"


@dataclass(frozen=True)
class Endpoint:
    key: str  # C++ member stem: <key>_publisher_ / <key>_rt_ / <key>_subscription_
    name: str  # the ROS name, relative to the controller's node ("~/..."); "" if name_from
    direction: Direction
    package: str  # the interface package (MESSAGES: the robot's messages package)
    message: str  # the message or service type within the package
    qos: str  # C++ expression of the QoS ("" for services: the default)
    feature: str  # the Features field that enables it ("" always)
    carries: tuple[str, ...] = ()  # core::State / core::Commands fields it carries
    stamped: bool = False  # has a std_msgs/Header stamped with the cycle's time
    switch: str = ""  # the adapter's condition (atomic<bool>s) that turns publishing on at runtime
    name_from: str = ""  # the name is given elsewhere (a parameter, the description)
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
    # Outputs, published every cycle from the snapshot of the core.
    Endpoint("joints_state", "~/joints_state", "publisher", MESSAGES, "JointsStates",
             DEFAULT_QOS, "", STATE, stamped=True),
    Endpoint("joints_command", "~/debug/joints_command", "publisher", MESSAGES, "JointsCommand",
             DEFAULT_QOS, "", COMMANDS, stamped=True),
    Endpoint("performance", "~/performance", "publisher", MESSAGES, "PacketPass",
             DEFAULT_QOS, "performance", ("validity_loss", "cycle_duration", "package_loss"),
             stamped=True, switch="publish_performance_"),
    Endpoint("distributors", "~/distributors_state", "publisher", MESSAGES, "DistributorsState",
             DEFAULT_QOS, "distributor_states",
             ("distributor_current", "distributor_voltage", "distributor_temperature"),
             stamped=True),
    Endpoint("safety_state", "~/safety_state", "publisher", "std_msgs", "UInt8",
             DEFAULT_QOS, "safety", ("safety_state",)),
    Endpoint("ill_conditioned", "~/ill_conditioned_cycles", "publisher", "std_msgs", "UInt64",
             DEFAULT_QOS, "posture_kinematics", ("ill_conditioned_cycles",)),
    Endpoint("odom", "~/odom", "publisher", "geometry_msgs", "TwistStamped",
             DEFAULT_QOS, "twist_odometry", ("odometry",), stamped=True,
             switch="publish_odometry_"),
    # The pose odometry: at the controller rate or odom_publish_rate (odom_due, publish()).
    Endpoint("odom_pose", "~/odom", "publisher", "nav_msgs", "Odometry",
             DEFAULT_QOS, "pose_odometry", ("odometry",), stamped=True,
             switch="publish_odometry_ && odom_due"),
    Endpoint("odom_tf", "/tf", "publisher", "tf2_msgs", "TFMessage",
             DEFAULT_QOS, "odom_tf", ("odometry",), switch="publish_odom_tf_ && odom_due"),
    # The wheel saturation of the last ACTIVE IK cycle (core/wheel_saturation.hpp).
    Endpoint("limited_twist", "~/debug/limited_twist", "publisher", "geometry_msgs",
             "TwistStamped", DEFAULT_QOS, "twist", ("limited_twist",), stamped=True),
    Endpoint("saturation_scale", "~/debug/saturation_scale", "publisher", "std_msgs", "Float64",
             DEFAULT_QOS, "twist", ("saturation_scale",)),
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

BY_KEY: dict[str, Endpoint] = {e.key: e for e in ENDPOINTS}


def endpoint(key: str) -> Endpoint:
    return BY_KEY[key]


def reserved_services() -> tuple[str, ...]:
    """Service names of the controller itself, in table order."""
    return tuple(e.service_name for e in ENDPOINTS if e.reserved)


def enabled(features: Features) -> tuple[Endpoint, ...]:
    return tuple(e for e in ENDPOINTS if not e.feature or getattr(features, e.feature))
