"""rclpy publishes and receives every message type over rmw_fastrtps_cpp (loopback)."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest
from ros2build import (
    MSG_PACKAGE_DIRS,
    RCLPY_LOOPBACK_SCRIPT,
    TIMINGS,
    package_id,
    prefix_env,
    ros2env,
    run_step,
)

pytestmark = pytest.mark.ros2

PI3HAT_DIRS = [p for p in MSG_PACKAGE_DIRS if p.name == "pi3hat_moteus_int_msgs"]
RECEIVE_TIMEOUT_S = 20.0


@pytest.mark.parametrize("src_dir", PI3HAT_DIRS, ids=[package_id(p) for p in PI3HAT_DIRS])
def test_rclpy_pub_sub_roundtrip(
    src_dir: Path,
    ros2_venv: Path,
    ros2_domain_id: int,
    msg_prefix: Callable[[Path], Path],
) -> None:
    prefix = msg_prefix(src_dir)
    env = prefix_env(prefix, venv=ros2_venv, domain_id=ros2_domain_id)
    step = run_step(
        "rclpy loopback",
        [
            str(ros2env.python_exe(ros2_venv)),
            str(RCLPY_LOOPBACK_SCRIPT),
            "--package",
            src_dir.name,
            "--timeout",
            str(RECEIVE_TIMEOUT_S),
        ],
        env,
        timeout=RECEIVE_TIMEOUT_S + 40,
    )
    TIMINGS["rclpy test (process)"] = step.seconds
    assert step.ok, step.describe()
    summary = json.loads(step.output.strip().splitlines()[-1])
    assert summary["rmw"] == "rmw_fastrtps_cpp"
    assert summary["domain_id"] == ros2_domain_id
    assert summary["discovery_range"] == "LOCALHOST"
    assert summary["missing"] == [] and summary["mismatched"] == {}
    assert summary["received"] == sorted(
        ["JointsCommand", "JointsStates", "PacketPass", "DistributorsState"]
    )
    assert summary["inequality_detected"] is True
