"""generator/model/endpoints.py is the one place a controller endpoint is named: the prose and
comments that still spell a name (docs, schema descriptions, parameter descriptions, core
comments) are held against its rows here, the adapter templates spell none, and each example's
generated adapter, package.xml and README carry exactly the enabled rows."""

from __future__ import annotations

import dataclasses
import re
import subprocess
from pathlib import Path

import pytest

from generator.model import endpoints
from generator.model.features import features
from generator.pipeline import discover
from generator.validate import checks
from tests.unit import examples

ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "generated"
ROS_NAME = re.compile(r"~/[A-Za-z_]+(?:/[A-Za-z_]+)*")
# `~/...` that are not this controller's endpoints: shell paths, the controller_manager's
# robot_description remapping.
NOT_ENDPOINTS = {"~/ws", "~/ws/src", "~/robot_description"}
# Templates that render every name from the table (v.endpoint.<key>.name / the row loops).
NAMELESS_TEMPLATES = ("src/__pkg__.cpp.j2", "include/__pkg__/__pkg__.hpp.j2", "README.md.j2",
                      "CMakeLists.txt.j2", "package.xml.j2")
ROBOTS = [p.parent.name for p in discover(ROOT / "robots")]


def _tracked() -> list[Path]:
    listed = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                            check=True).stdout.split()
    return [ROOT / f for f in listed if not f.startswith("generated/")
            and f != "generator/model/endpoints.py" and (ROOT / f).is_file()]


def test_reserved_services_are_the_fixed_service_rows() -> None:
    assert endpoints.reserved_services() == ("activate_srv", "emergency_srv", "set_wheel_mode",
                                             "reset_odometry", "set_odometry")
    assert endpoints.reserved_services() == checks.RESERVED_SERVICES


# Rows of one name that are alternatives (by their features): ~/odom is a TwistStamped or a
# nav_msgs/Odometry, ~/twist_cmd a Twist or a TwistStamped.
ALTERNATIVES = ({"twist_odometry", "pose_odometry"}, {"plain_twist", "stamped_twist"})


def test_keys_and_names_are_unique() -> None:
    keys = [e.key for e in endpoints.ENDPOINTS]
    features: dict[str, list[str]] = {}
    for e in endpoints.ENDPOINTS:
        if e.name:
            features.setdefault(e.name, []).append(e.feature)
    assert len(set(keys)) == len(keys)
    assert all(len(f) == 1 or set(f) in ALTERNATIVES for f in features.values())
    assert all(bool(e.name) != bool(e.name_from) for e in endpoints.ENDPOINTS)


def test_the_alternatives_exclude_each_other() -> None:
    for name in ("omnicar", "skidsteer"):  # a pose and a twist ~/odom
        f = features(examples.robot(name))
        assert not (f.twist_odometry and f.pose_odometry)
        assert f.plain_twist and not f.stamped_twist  # the examples: omni_controller's Twist
        names = [e.name for e in endpoints.enabled(f)]
        assert len(set(names)) == len(names)
    stamped = dataclasses.replace(
        features(examples.robot("omnicar")), plain_twist=False, stamped_twist=True)
    rows = {e.name: e.message for e in endpoints.enabled(stamped)}
    assert rows["~/twist_cmd"] == "TwistStamped" and rows["~/odom"] == "Odometry"


def test_every_name_in_the_tree_is_a_row() -> None:
    """A renamed or removed endpoint leaves no stale name in docs, schema or comments."""
    names = {e.name for e in endpoints.ENDPOINTS if e.name}
    stale = set()
    for path in _tracked():
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        stale |= {(path.relative_to(ROOT).as_posix(), n) for n in ROS_NAME.findall(text)
                  if n not in names | NOT_ENDPOINTS}
    assert sorted(stale) == []


@pytest.mark.parametrize("template", NAMELESS_TEMPLATES)
def test_the_adapter_templates_spell_no_name(template: str) -> None:
    text = (ROOT / "templates" / "controller" / "__pkg__" / template).read_text(encoding="utf-8")
    assert ROS_NAME.findall(text) == []


def _view(robot: str):  # type: ignore[no-untyped-def]
    from generator.pipeline import describe
    from generator.render.view import controller_view
    described = describe(ROOT / "robots" / robot)
    assert described.ok and described.robot is not None and described.kinematics is not None
    return controller_view(described.robot, described.kinematics)


@pytest.mark.parametrize("robot", ROBOTS)
def test_the_generated_package_carries_the_enabled_rows(robot: str) -> None:
    view = _view(robot)
    package = GENERATED / robot / view.package
    source = (package / "src" / f"{view.package}.cpp").read_text(encoding="utf-8")
    readme = (package / "README.md").read_text(encoding="utf-8")
    xml = (package / "package.xml").read_text(encoding="utf-8")
    enabled = {e.name for e in view.endpoints}  # a name of alternative rows: either one
    for e in endpoints.ENDPOINTS:
        if not e.name:
            continue
        assert (f'"{e.name}"' in source) == (e.name in enabled), (robot, e.name)
        assert (f"| `{e.name}` |" in readme) == (e.name in enabled), (robot, e.name)
    for e in view.endpoints:
        assert f"<{e.type}>" in source, (robot, e.key)  # the enabled row's message
    for e in view.endpoints:
        assert f"<depend>{e.package}</depend>" in xml, (robot, e.package)
