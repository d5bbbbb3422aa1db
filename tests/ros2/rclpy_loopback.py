"""Publish each message type of an interface package over rmw_fastrtps_cpp and
check that a subscriber in the same node receives an equal copy.

Runs in the ROS 2 venv (``ros2env run --prefix <install> -- python ...``), not
under pytest: one process, one node, one publisher and one subscriber per
type, loopback discovery only.  Prints a JSON summary on its last line; exit
status 0 when every type arrived intact, 1 when not, 2 on a time-out.

    python rclpy_loopback.py [--package pi3hat_moteus_int_msgs] [--timeout 20]
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
import time
from typing import Any

JOINTS = [
    "LF_WHEEL_JNT",
    "LH_WHEEL_JNT",
    "RF_WHEEL_JNT",
    "RH_WHEEL_JNT",
    "LF_HFE",
    "LF_KFE",
    "LH_HFE",
    "LH_KFE",
    "RF_HFE",
    "RF_KFE",
    "RH_HFE",
    "RH_KFE",
]


def series(base: float, step: float, n: int = len(JOINTS)) -> list[float]:
    return [base + step * i for i in range(n)]


def make_messages(msg_module: Any, stamp: Any) -> dict[str, Any]:
    """One realistic instance of each message of pi3hat_moteus_int_msgs."""
    from std_msgs.msg import Header  # type: ignore[import-not-found]

    def header(frame: str) -> Any:
        return Header(stamp=stamp, frame_id=frame)

    n = len(JOINTS)
    return {
        "JointsCommand": msg_module.JointsCommand(
            header=header("base_link"),
            name=JOINTS,
            position=series(-0.8, 0.125),
            velocity=series(2.5, -0.25),
            effort=series(0.0, 0.5),
            kp_scale=[1.0] * n,
            kd_scale=[0.75] * n,
        ),
        "JointsStates": msg_module.JointsStates(
            header=header("base_link"),
            name=JOINTS,
            position=series(-0.79, 0.125),
            velocity=series(2.4, -0.25),
            effort=series(0.1, 0.5),
            current=series(1.5, 0.2),
            temperature=series(31.0, 0.5),
            sec_enc_pos=series(-0.78, 0.125),
            sec_enc_vel=series(2.3, -0.25),
            voltage=[24.2] * n,
            power=series(36.0, 1.5),
        ),
        "PacketPass": msg_module.PacketPass(
            header=header("pi3hat"),
            valid=0.995,
            cycle_dur=0.001,
            write2read_dur=0.00035,
            name=JOINTS,
            pack_loss=series(0.0, 0.001),
        ),
        "DistributorsState": msg_module.DistributorsState(
            header=header("base_link"),
            name=["power_dist_front", "power_dist_rear"],
            current=[12.5, 11.75],
            voltage=[24.1, 24.0],
            temperature=[38.5, 37.0],
        ),
    }


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--package", default="pi3hat_moteus_int_msgs")
    parser.add_argument("--timeout", type=float, default=20.0)
    args = parser.parse_args()

    import rclpy  # type: ignore[import-not-found]
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile, QoSReliabilityPolicy  # type: ignore[import-not-found]

    msg_module = importlib.import_module(f"{args.package}.msg")
    rclpy.init()
    node = rclpy.create_node("mulinex_msg_loopback")
    summary: dict[str, Any] = {
        "rmw": rclpy.get_rmw_implementation_identifier(),
        "domain_id": node.context.get_domain_id(),
        "discovery_range": os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE"),
    }
    try:
        sent = make_messages(msg_module, node.get_clock().now().to_msg())
        received: dict[str, Any] = {}
        qos = QoSProfile(
            depth=10,
            reliability=QoSReliabilityPolicy.RELIABLE,
            durability=QoSDurabilityPolicy.VOLATILE,
        )
        publishers = {}
        for type_name, message in sent.items():
            topic = f"/mulinex_loopback/{type_name}"

            def on_message(msg: Any, type_name: str = type_name) -> None:
                received.setdefault(type_name, msg)

            node.create_subscription(type(message), topic, on_message, qos)
            publishers[type_name] = node.create_publisher(type(message), topic, qos)

        started = time.monotonic()
        deadline = started + args.timeout
        next_publish = started
        published = 0
        while len(received) < len(sent) and time.monotonic() < deadline:
            now = time.monotonic()
            if now >= next_publish:
                # Re-publish what is missing until discovery has matched.
                for type_name, pub in publishers.items():
                    if type_name not in received and pub.get_subscription_count() > 0:
                        pub.publish(sent[type_name])
                        published += 1
                next_publish = now + 0.1
            rclpy.spin_once(node, timeout_sec=0.05)

        summary["seconds"] = round(time.monotonic() - started, 3)
        summary["published"] = published
        summary["received"] = sorted(received)
        missing = sorted(set(sent) - set(received))
        mismatched = sorted(k for k, v in received.items() if v != sent[k])
        summary["missing"] = missing
        # The comparison below must be able to fail: a changed copy is unequal.
        changed = type(sent["JointsCommand"])(
            **{
                f: getattr(sent["JointsCommand"], f)
                for f in sent["JointsCommand"].get_fields_and_field_types()
            }
        )
        changed.position = [*changed.position[:-1], changed.position[-1] + 1e-9]
        summary["inequality_detected"] = changed != sent["JointsCommand"]
        summary["mismatched"] = {k: [repr(sent[k]), repr(received[k])] for k in mismatched}
        if missing:
            print(json.dumps(summary))
            return 2
        print(json.dumps(summary))
        return 1 if mismatched else 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
