"""A plain CMake C++ program uses the built package's headers and libraries."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from ros2build import (
    MSG_PACKAGE_DIRS,
    TIMINGS,
    build_cpp_check,
    package_id,
    prefix_env,
    run_step,
)

pytestmark = pytest.mark.ros2

PI3HAT_DIRS = [p for p in MSG_PACKAGE_DIRS if p.name == "pi3hat_moteus_int_msgs"]


@pytest.mark.parametrize("src_dir", PI3HAT_DIRS, ids=[package_id(p) for p in PI3HAT_DIRS])
def test_cpp_fills_checks_and_roundtrips_messages(
    src_dir: Path,
    ros2_venv: Path,
    msg_prefix: Callable[[Path], Path],
    tmp_path: Path,
) -> None:
    prefix = msg_prefix(src_dir)
    build, exe = build_cpp_check(prefix, tmp_path, package=src_dir.name, venv=ros2_venv)
    for step in build.steps:
        TIMINGS[f"C++ test: {step.name}"] = step.seconds
    failed = build.failed
    assert failed is None, failed.describe() if failed else ""

    run = run_step("msg_roundtrip", [str(exe)], prefix_env(prefix, venv=ros2_venv), timeout=60)
    TIMINGS["C++ test: run"] = run.seconds
    assert run.ok, run.describe()
    assert "rmw rmw_fastrtps_cpp" in run.output
    assert "checks passed, 0 failed" in run.output, run.output
    for name in ("JointsCommand", "JointsStates", "PacketPass", "DistributorsState"):
        assert f"{name}: " in run.output and "bytes of CDR" in run.output, name
