"""The generated <ros2_control> tag of every hardware profile, for every example robot from
its one description (only hardware.profile / interfaces changed), expanded by the real
xacro inside the robot's own model and checked against the software that reads it:

- pi3hat: the real Mulinex hardware interface (pi3hat_plugin.py re-enacts its on_init and
  exports from its source, commit 297f2a1): on_init succeeds, and every interface the
  generated controller claims is exported — each motor exports exactly its claims;
- ros2_control's URDF parser (hardware_interface/src/component_parser.cpp, jazzy branch):
  every <joint> of the tag is a joint of the URDF and not a fixed one, the URDF is a tree;
  and its ResourceManager::validate_storage (humble and jazzy): every interface the tag
  lists must be exported by the plugin ("Discrepancy between robot description file (urdf)
  and actually exported HW interfaces"), so each tag lists exactly what its plugin exports;
- gazebo: gz_ros2_control's GazeboSimSystem (ign_ros2_control on Humble) exports position,
  velocity and effort of joints only; its Gazebo system plugin element loads the
  generated controllers YAML;
- mock: mock_components/GenericSystem lists every claimed interface with an initial value,
  and with calculate_dynamics would refuse several command interfaces per joint.
"""

from __future__ import annotations

import math
import re
import shutil
import xml.etree.ElementTree as ET
from collections import Counter
from functools import cache
from pathlib import Path
from typing import Any

import pi3hat_plugin
import pytest
import yaml
from generation_support import ROBOT_NAMES, ROBOTS

from generator.pipeline import Described, describe_and_render
from generator.source.load import expand_urdf
from generator.source.urdf import parse_urdf

# profile variant -> hardware keys set on the example's description
VARIANTS: dict[str, dict[str, Any]] = {
    "pi3hat": {"profile": "pi3hat"},
    "gazebo": {"profile": "gazebo"},
    "mock-pi3hat": {"profile": "mock", "interfaces": "pi3hat"},
    "mock-sim": {"profile": "mock", "interfaces": "sim"},
    "custom": {"profile": "custom", "interfaces": "pi3hat",
               "custom": {"plugin": "my_hw/MyPi3HatSystem", "parameters": {"port": "can0"}}},
}
GAZEBO = {"jazzy": ("gz_ros2_control/GazeboSimSystem", "gz_ros2_control-system",
                    "gz_ros2_control::GazeboSimROS2ControlPlugin"),
          "humble": ("ign_ros2_control/IgnitionSystem", "ign_ros2_control-system",
                     "ign_ros2_control::IgnitionROS2ControlPlugin")}
GAZEBO_INTERFACES = ("position", "velocity", "effort")  # GazeboSimSystem::initSim
MOCK_PLUGIN = "mock_components/GenericSystem"


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("hardware_tags")


@cache
def _variant(root: Path, robot: str, variant: str) -> tuple[Described, dict[str, str]]:
    """The robot described with the variant's hardware keys, and its rendered package."""
    target = root / variant / robot
    if not target.exists():
        shutil.copytree(ROBOTS / robot, target, symlinks=True)
        data = yaml.safe_load((ROBOTS / robot / "robot.yaml").read_text(encoding="utf-8"))
        data["hardware"] = {k: v for k, v in data["hardware"].items()
                            if k != "interfaces"} | VARIANTS[variant]
        (target / "robot.yaml").write_text(yaml.safe_dump(data, sort_keys=False),
                                           encoding="utf-8")
    described, rendered = describe_and_render(target / "robot.yaml")
    assert rendered is not None, [d.format() for d in described.diagnostics]
    assert not [d for d in described.diagnostics if d.is_error]
    return described, {path: data.decode("utf-8") for path, data in rendered.files.items()}


def variant(workdir: Path, robot: str, name: str) -> tuple[Described, dict[str, str]]:
    return _variant(workdir, robot, name)


def claimed(files: dict[str, str], robot: str, array: str) -> list[str]:
    source = files[f"{robot}_controller/src/{robot}_controller.cpp"]
    found = re.search(r"constexpr std::array<const char \*, (\d+)> " + array +
                      r"\{\{(.*?)\}\};", source, flags=re.DOTALL)
    assert found, array
    names = re.findall(r'"([^"\\]*)"', found[2])
    assert len(names) == int(found[1])
    return names


def full_urdf(workdir: Path, described: Described, files: dict[str, str], name: str,
              mock: bool) -> str:
    """The robot's own model with the generated macro called in it, through real xacro."""
    robot = described.robot
    assert robot is not None
    package = workdir / name / "share" / f"{robot.name}_controller"
    for rel, text in files.items():
        path = package.parent / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    body = ET.fromstring(robot.facts.xml)
    body.attrib["xmlns:xacro"] = "http://www.ros.org/wiki/xacro"
    ET.SubElement(body, "xacro:include",
                  filename=f"$(find {robot.name}_controller)/urdf/{robot.name}.ros2_control.xacro")
    ET.SubElement(body, f"xacro:{robot.name}_ros2_control",
                  use_mock_hardware=str(mock).lower())
    wrapper = package.parent / f"{robot.name}_{mock}.urdf.xacro"
    wrapper.write_text(ET.tostring(body, encoding="unicode"), encoding="utf-8")
    return expand_urdf(wrapper, {}, {f"{robot.name}_controller": package})


def ros2_control_parser_rules(urdf: str) -> ET.Element:
    """component_parser.cpp (jazzy) parse_control_resources_from_urdf: one tag here, each
    <joint> a URDF joint ("Joint '…' not found in URDF") that is not fixed ("Fixed joints do
    not make sense in ros2_control"), params named and non-empty, a <plugin>."""
    root = ET.fromstring(urdf)
    tags = root.findall("ros2_control")
    assert len(tags) == 1
    tag = tags[0]
    assert tag.attrib["type"] == "system" and tag.attrib["name"]
    assert (tag.findtext("hardware/plugin") or "").strip()
    joints = {j.attrib["name"]: j.attrib["type"] for j in root.findall("joint")}
    for joint in tag.findall("joint"):
        assert joint.attrib["name"] in joints, f"Joint '{joint.attrib['name']}' not found in URDF"
        assert joints[joint.attrib["name"]] != "fixed", joint.attrib["name"]
    for param in tag.iter("param"):
        assert param.attrib.get("name") and (param.text or "").strip()
    parse_urdf(urdf)  # urdf::Model::initString: a tree Pinocchio (urdfdom) reads
    return tag


def listed(tag: ET.Element) -> tuple[list[str], list[str]]:
    commands = [f"{c.attrib['name']}/{i.attrib['name']}" for c in tag if c.tag != "hardware"
                for i in c.findall("command_interface")]
    states = [f"{c.attrib['name']}/{i.attrib['name']}" for c in tag if c.tag != "hardware"
              for i in c.findall("state_interface")]
    return commands, states


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_pi3hat_tag_is_accepted_by_the_real_hardware_interface(workdir: Path,
                                                               robot: str) -> None:
    described, files = variant(workdir, robot, "pi3hat")
    tag = ros2_control_parser_rules(full_urdf(workdir, described, files, "pi3hat", False))
    loaded = pi3hat_plugin.on_init(tag)
    commands, states = claimed(files, robot, "kCommandInterfaces"), claimed(
        files, robot, "kStateInterfaces")
    exported = loaded.state_interfaces()
    assert sorted(set(states) - set(exported)) == []
    assert sorted(set(commands) - set(loaded.command_interfaces())) == []
    # each motor exports what the controller claims of it (nothing carried over), and of what
    # it exports the controller leaves out only the packet loss, when ~/performance is off
    # (model/interface_use.py: its only reader)
    assert described.robot is not None
    for m in loaded.motors:
        mine = {s for s in exported if s.split("/")[0] in (m.name, f"{m.name}_second_encoder")}
        wanted = {s for s in states if s.split("/")[0] in (m.name, f"{m.name}_second_encoder")}
        unclaimed = set() if described.robot.publish.performance else {f"{m.name}/package_loss"}
        assert (wanted - mine, mine - wanted) == (set(), unclaimed), m.name
        assert m.options["actuator_trasmission"] != 0.0  # the plugin divides by it
        assert m.options["max_effort"] > 0.0  # feed-forward torque clamped to it
        if any(s.startswith(f"{m.name}_second_encoder/") for s in states):
            assert m.source in (0, 1, 2) and m.options["second_encoder_trasmission"] > 0.0
    # the distributors are <joint>s now; the system states are Pi3Hat/..., hard-coded
    robot_model = described.robot
    assert robot_model is not None
    assert [d.name for d in loaded.distributors] == list(robot_model.distributors)
    assert {s for s in states if s.startswith("Pi3Hat/")} == ({
        "Pi3Hat/validity_loss", "Pi3Hat/cycle_duration"} if robot_model.publish.performance
        else set())  # read by ~/performance only
    # the interfaces the tag lists under each joint are exactly what the plugin exports
    listed_commands, listed_states = listed(tag)
    assert Counter(listed_commands) == Counter(loaded.command_interfaces())
    assert Counter(listed_states) == Counter(
        s for s in exported if s.split("/")[0] in {j.attrib["name"] for j in tag.findall("joint")})


def test_the_plugin_rules_refuse_the_tags_of_before(workdir: Path) -> None:
    """The re-enacted rules are not vacuous: the previous tag (no per-joint params, the
    distributors as <gpio>) fails as the real plugin did ("Parsing jnt LF_WHEEL_JNT ID
    throw"); a resolution left out is carried over from the motor before."""
    described, files = variant(workdir, "omniquad", "pi3hat")
    tag = ET.fromstring(full_urdf(workdir, described, files, "pi3hat", False)).find(
        "ros2_control")
    assert tag is not None
    old = ET.fromstring(ET.tostring(tag))
    for joint in old.findall("joint"):
        for param in joint.findall("param"):
            joint.remove(param)
    with pytest.raises(pi3hat_plugin.Refused, match="Parsing jnt LF_WHEEL_JNT ID throw"):
        pi3hat_plugin.on_init(old)
    carried = ET.fromstring(ET.tostring(tag))
    second = carried.findall("joint")[1]  # LH_WHEEL_JNT follows LF_WHEEL_JNT
    for param in second.findall("param"):
        if param.attrib["name"] == "temperature_res":
            param.text = "0"
        if param.attrib["name"] == "q_current_res":
            second.remove(param)  # left out: LF_WHEEL_JNT's 8 carries over
    loaded = pi3hat_plugin.on_init(carried)
    exported = set(loaded.state_interfaces())
    assert "LH_WHEEL_JNT/temperature" not in exported
    assert "LH_WHEEL_JNT/q_current" in exported
    bad = ET.fromstring(ET.tostring(tag))
    for param in bad.findall("hardware/param"):
        param.attrib["name"] = "main_timeout"
        break
    with pytest.raises(pi3hat_plugin.Refused, match="main_timeout"):
        pi3hat_plugin.on_init(bad)


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_gazebo_tag(workdir: Path, robot: str) -> None:
    described, files = variant(workdir, robot, "gazebo")
    model = described.robot
    assert model is not None
    urdf = full_urdf(workdir, described, files, "gazebo", False)
    tag = ros2_control_parser_rules(urdf)
    system, filename, name = GAZEBO[model.ros.distro]
    assert [p.text for p in tag.iter("plugin")] == [system]
    commands, states = claimed(files, robot, "kCommandInterfaces"), claimed(
        files, robot, "kStateInterfaces")
    for joint in tag.findall("joint"):
        kinds = [c.attrib["name"] for c in joint.findall("command_interface")]
        assert len(kinds) == 1 and kinds[0] in GAZEBO_INTERFACES
        assert {s.attrib["name"] for s in joint.findall("state_interface")} <= set(
            GAZEBO_INTERFACES)
    assert tag.findall("gpio") == []
    listed_commands, listed_states = listed(tag)
    assert Counter(listed_commands) == Counter(commands)
    assert set(states) <= set(listed_states)
    # wheels velocity, joints effort: the Mulinex description's Gazebo convention
    wheels = set(model.wheels.joints)
    assert all(c.endswith("/velocity") == (c.split("/")[0] in wheels) for c in commands)
    plugins = ET.fromstring(urdf).findall("gazebo/plugin")
    assert [(p.attrib["filename"], p.attrib["name"]) for p in plugins] == [(filename, name)]
    parameters = Path(plugins[0].findtext("parameters") or "")
    config = yaml.safe_load(parameters.read_text(encoding="utf-8"))
    assert parameters.name == f"{robot}_controllers.yaml"
    assert model.ros.controller_name in config["controller_manager"]["ros__parameters"]
    # the complete description of sim_gazebo:=true expands to the robot with the same tag
    share = workdir / "gazebo" / "share"
    complete = expand_urdf(share / f"{robot}_controller/urdf/{robot}_gazebo.urdf.xacro", {},
                           {f"{robot}_controller": share / f"{robot}_controller"})
    assert ET.tostring(ros2_control_parser_rules(complete)) == ET.tostring(tag)
    # ... and the robot's joints (the examples' root has no inertia to carry off it: nothing
    # added; test_bringup covers a root with inertia)
    assert {j.attrib["name"] for j in ET.fromstring(complete).findall("joint")} == {
        j.attrib["name"] for j in ET.fromstring(urdf).findall("joint")}


@pytest.mark.parametrize("interfaces", ["pi3hat", "sim"])
@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_mock_tag(workdir: Path, robot: str, interfaces: str) -> None:
    described, files = variant(workdir, robot, f"mock-{interfaces}")
    tag = ros2_control_parser_rules(full_urdf(workdir, described, files, f"mock-{interfaces}",
                                              False))
    assert [p.text for p in tag.iter("plugin")] == [MOCK_PLUGIN]
    assert [p.attrib["name"] for p in tag.findall("hardware/param")] == []  # no dynamics
    commands, states = claimed(files, robot, "kCommandInterfaces"), claimed(
        files, robot, "kStateInterfaces")
    listed_commands, listed_states = listed(tag)
    assert Counter(listed_commands) == Counter(commands)
    assert Counter(listed_states) == Counter(states)
    for state in tag.iter("state_interface"):
        initial = [p.text for p in state.findall("param") if p.attrib["name"] == "initial_value"]
        assert len(initial) == 1 and math.isfinite(float(initial[0] or "nan"))
    # GenericSystem (jazzy) with calculate_dynamics: one of position/velocity per joint
    per_joint = Counter(c.split("/")[0] for c in commands
                        if c.split("/")[1] in ("position", "velocity", "acceleration"))
    assert (max(per_joint.values(), default=1) > 1) == (interfaces == "pi3hat")


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_every_profile_has_a_mock_variant_of_its_interfaces(workdir: Path, robot: str) -> None:
    for name in ("pi3hat", "gazebo", "custom"):
        described, files = variant(workdir, robot, name)
        tag = ros2_control_parser_rules(full_urdf(workdir, described, files, name, True))
        assert [p.text for p in tag.iter("plugin")] == [MOCK_PLUGIN]
        listed_commands, listed_states = listed(tag)
        assert Counter(listed_commands) == Counter(claimed(files, robot, "kCommandInterfaces"))
        assert Counter(listed_states) == Counter(claimed(files, robot, "kStateInterfaces"))


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_custom_tag(workdir: Path, robot: str) -> None:
    described, files = variant(workdir, robot, "custom")
    tag = ros2_control_parser_rules(full_urdf(workdir, described, files, "custom", False))
    assert [p.text for p in tag.iter("plugin")] == ["my_hw/MyPi3HatSystem"]
    hardware = tag.find("hardware")
    assert hardware is not None and pi3hat_plugin.params(hardware) == {"port": "can0"}
    listed_commands, listed_states = listed(tag)
    assert Counter(listed_commands) == Counter(claimed(files, robot, "kCommandInterfaces"))
    assert Counter(listed_states) == Counter(claimed(files, robot, "kStateInterfaces"))
    package = files[f"{robot}_controller/package.xml"]
    assert "<exec_depend>my_hw</exec_depend>" in package
