"""The example robots, described and viewed once per test session (shared by the unit tests
of the view, parameters, hardware and plan modules)."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from generator.model.robot import Robot
from generator.pipeline import describe
from generator.render.view import ControllerView, controller_view

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ("hexacar", "kiwi", "octocar", "omnicar", "omniquad", "quadruped", "skidsteer")


@cache
def robot(name: str) -> Robot:
    described = describe(ROOT / "robots" / name)
    assert described.ok and described.robot is not None
    return described.robot


@cache
def view(name: str) -> ControllerView:
    described = describe(ROOT / "robots" / name)
    assert described.robot is not None and described.kinematics is not None
    return controller_view(described.robot, described.kinematics)
