"""Every wheeled example can declare wheels.motion_limits (skidsteer does in its description;
here omnicar and omniquad with limits added): the description validates, the
generated package has the motion limits stage, and its own core GoogleTests (those of the
stage included: exact ramps, the S-curve, the bounds over random periods, control_toolbox's
outputs, the ramped stops) compile warning-free and pass."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from generation_support import ROBOTS, compile_and_run_core_tests

pytestmark = pytest.mark.cpp

LIMITS = {  # what each example declares (its drive's axes)
    "omnicar": "  motion_limits:\n    x: {acceleration: 1.0, deceleration: 2.0, jerk: 10.0}\n"
               "    y: {acceleration: 1.0}\n    z: {acceleration: 3.0, deceleration: 6.0}\n",
    "omniquad": "  motion_limits:\n    x: {acceleration: 0.8, jerk: 4.0}\n"
                "    z: {deceleration: 4.0}\n",
}  # skidsteer declares its own (robots/skidsteer/robot.yaml): test_core_cpp.py runs its tests


def _with_limits(name: str, tmp_path: Path) -> Path:
    robots = tmp_path / "robots"
    shutil.copytree(ROBOTS, robots)
    yaml = robots / name / "robot.yaml"
    lines = yaml.read_text(encoding="utf-8").splitlines(keepends=True)
    at = next(i for i, line in enumerate(lines) if line.startswith("  twist_limits:")) + 1
    lines[at:at] = [LIMITS[name]]
    yaml.write_text("".join(lines), encoding="utf-8")
    return robots / name


@pytest.mark.parametrize("name", sorted(LIMITS))
def test_an_example_with_motion_limits_passes_its_own_tests(name: str, tmp_path: Path) -> None:
    listed = compile_and_run_core_tests(_with_limits(name, tmp_path), name, tmp_path)
    assert "MotionLimits." in listed
    for test in ("NoBoundIsExceededOverRandomPeriodsAndTargets",
                 "AJerkLimitedSCurveReachesItsTargetWithoutOvershoot",
                 "ALostStreamRampsDownThenGoesInactive"):
        assert f"  {test}" in listed
    package = tmp_path / "generated" / name / f"{name}_controller"
    header = package / "include" / f"{name}_controller" / "core" / "motion_limits.hpp"
    assert header.is_file()
    parameters = (package / "src" / f"{name}_controller_parameters.yaml").read_text(
        encoding="utf-8")
    assert "max_deceleration" in parameters
