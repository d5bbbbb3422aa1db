"""The generated bring-up (issue 20), per distro and profile, against the upstream sources:

- the launch file, imported with stub `launch`/`launch_ros` modules that record every action:
  its arguments, the spawners (controller_manager/spawner.py, humble and jazzy branches of
  ros2_control: --controller-manager-timeout, --param-file, and --controller-type which only
  Humble's spawner has), and the OnProcessExit handler of each spawner, which must raise on a
  non-zero exit (launch/launch_service.py, humble and jazzy: run_async returns 1 only when an
  exception is raised; a Shutdown event alone ends with 0) and not while shutting down;
- the controllers yaml: each type in the controller's own section (what
  controller_manager_services.set_controller_parameters_from_param_files reads) and the
  joint_state_broadcaster's extra_joints (joint_state_broadcaster_parameters.yaml);
- package.xml against the packages each distro releases (DISTRO_PACKAGES, data below);
- the mock URDF: no inertia on the root link (kdl_parser's warning), every frame kept.
"""

from __future__ import annotations

import importlib.util
import re
import shutil
import sys
import types
import xml.etree.ElementTree as ET
from functools import cache
from pathlib import Path
from typing import Any

import catkin_pkg.package
import pytest
import yaml
from generation_support import ROBOT_NAMES, ROBOTS

from generator.base.diagnostics import Severity
from generator.pipeline import Described, describe_and_render

# Released packages the generated package.xml may name, per distro (rosdistro's
# <distro>/distribution.yaml); pi3hat_hw_interface is in neither.
COMMON = {
    "ament_cmake", "ament_cmake_gmock", "ament_cmake_gtest", "ament_index_python",
    "controller_interface", "controller_manager", "controller_manager_msgs",
    "generate_parameter_library", "geometry_msgs", "hardware_interface",
    "joint_state_broadcaster", "launch", "launch_ros", "launch_testing",
    "launch_testing_ament_cmake", "pluginlib", "rclcpp", "rclcpp_lifecycle", "rclpy",
    "realtime_tools", "robot_state_publisher", "ros_gz_bridge", "ros_gz_sim", "rviz2",
    "sensor_msgs", "std_msgs", "std_srvs", "tf2_ros_py", "xacro",
    # the pose odometry: nav_msgs and tf2_msgs (ros2/common_interfaces, ros2/geometry2) and
    # control_msgs (ros-controls/control_msgs: 4.x in Humble, 5.x in Jazzy) are in both
    "control_msgs", "nav_msgs", "tf2_msgs",
}
DISTRO_PACKAGES = {"humble": COMMON | {"ign_ros2_control"}, "jazzy": COMMON | {"gz_ros2_control"}}
GAZEBO_PACKAGE = {"humble": "ign_ros2_control", "jazzy": "gz_ros2_control"}
MESSAGES = "pi3hat_moteus_int_msgs"  # generated alongside (in the workspace)
DISTROS = ("humble", "jazzy")
PROFILES = ("pi3hat", "gazebo", "mock")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("bringup")


@cache
def _render(root: Path, robot: str, distro: str, profile: str) -> tuple[Described, dict[str, str]]:
    target = root / f"{distro}-{profile}" / robot
    if not target.exists():
        shutil.copytree(ROBOTS / robot, target, symlinks=True)
        data = yaml.safe_load((ROBOTS / robot / "robot.yaml").read_text(encoding="utf-8"))
        data.setdefault("ros", {})["distro"] = distro
        data["hardware"] = {k: v for k, v in data["hardware"].items()
                            if k != "interfaces"} | {"profile": profile}
        if profile == "mock":
            data["hardware"]["interfaces"] = "sim" if robot == "skidsteer" else "pi3hat"
        (target / "robot.yaml").write_text(yaml.safe_dump(data, sort_keys=False),
                                           encoding="utf-8")
    described, rendered = describe_and_render(target / "robot.yaml")
    assert rendered is not None, [d.format() for d in described.diagnostics]
    return described, {p: b.decode("utf-8") for p, b in rendered.files.items()}


def render(root: Path, robot: str, distro: str, profile: str) -> dict[str, str]:
    return _render(root, robot, distro, profile)[1]


def mock(root: Path, robot: str) -> tuple[Any, dict[str, str]]:
    """The robot on mock hardware (Jazzy): its model and rendered files."""
    described, files = _render(root, robot, "jazzy", "mock")
    assert described.robot is not None
    return described.robot, files


def file(files: dict[str, str], suffix: str) -> str:
    (name,) = [p for p in files if p.endswith(suffix)]
    return files[name]


# --- stub launch modules -------------------------------------------------------------------

class Recorded:
    """Any launch class: keeps its positional and keyword arguments."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.args, self.kwargs = args, kwargs


def _stubs() -> dict[str, types.ModuleType]:
    names = {
        "launch": ["LaunchDescription"],
        "launch.actions": ["DeclareLaunchArgument", "IncludeLaunchDescription", "OpaqueFunction",
                           "RegisterEventHandler"],
        "launch.conditions": ["IfCondition"],
        "launch.event_handlers": ["OnProcessExit"],
        "launch.launch_description_sources": ["PythonLaunchDescriptionSource"],
        "launch.substitutions": ["Command", "LaunchConfiguration", "PathJoinSubstitution"],
        "launch_ros": [],
        "launch_ros.actions": ["Node"],
        "launch_ros.parameter_descriptions": ["ParameterValue"],
        "launch_ros.substitutions": ["FindPackageShare"],
    }
    modules = {}
    for module, classes in names.items():
        m = types.ModuleType(module)
        for c in classes:
            setattr(m, c, type(c, (Recorded,), {}))
        modules[module] = m
    config = modules["launch.substitutions"].LaunchConfiguration
    config.perform = lambda self, context: context.values[self.args[0]]  # type: ignore[attr-defined]
    return modules


def load_launch(source: str, tmp: Path) -> tuple[types.ModuleType, Any]:
    path = tmp / "stubbed.launch.py"
    path.write_text(source, encoding="utf-8")
    saved = {k: sys.modules.get(k) for k in _stubs()}
    sys.modules.update(_stubs())
    try:
        spec = importlib.util.spec_from_file_location("stubbed_launch", path)
        assert spec and spec.loader
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module, module.generate_launch_description()
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v


def kind(entity: Any) -> str:
    return type(entity).__name__


class Context:
    def __init__(self, values: dict[str, str], shutdown: bool = False) -> None:
        self.values, self.is_shutdown = values, shutdown


class Exited:
    def __init__(self, returncode: int) -> None:
        self.returncode = returncode


def text(arg: Any) -> str:
    return f"$({arg.args[0]})" if kind(arg) == "LaunchConfiguration" else \
        "<config>" if kind(arg) == "PathJoinSubstitution" else str(arg)


@pytest.mark.parametrize("distro", DISTROS)
@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_launch_description(workdir: Path, tmp_path: Path, robot: str, distro: str) -> None:
    described, files = _render(workdir, robot, distro, "gazebo" if robot == "skidsteer"
                               else "pi3hat")
    model = described.robot
    assert model is not None
    _, description = load_launch(file(files, "_control.launch.py"), tmp_path)
    entities = description.args[0]
    arguments = {e.args[0]: e.kwargs["default_value"] for e in entities
                 if kind(e) == "DeclareLaunchArgument"}
    expected = {"controller_manager": "/controller_manager", "controller_manager_timeout": "30.0",
                "use_mock_hardware": "false", "start_controller_manager": "false",
                "robot_description_file": "", "joint_state_broadcaster": "true",
                "rviz": "false"}
    if robot == "skidsteer":
        expected |= {"sim_gazebo": "false", "world": "empty.sdf"}
    assert arguments == expected
    nodes = [e for e in entities if kind(e) == "Node"]
    spawners = [n for n in nodes if n.kwargs["executable"] == "spawner"]
    controller = model.ros.controller_name
    plugin = f"{robot}_controller/" + "".join(p.capitalize() for p in robot.split("_")) + \
        "Controller"
    types_ = {"joint_state_broadcaster": "joint_state_broadcaster/JointStateBroadcaster",
              controller: plugin}
    assert [s.kwargs["arguments"][0] for s in spawners] == ["joint_state_broadcaster", controller]
    for s in spawners:
        args = [text(a) for a in s.kwargs["arguments"]]
        name = args[0]
        want = [name, "--controller-manager", "$(controller_manager)",
                "--controller-manager-timeout", "$(controller_manager_timeout)",
                "--param-file", "<config>"]
        if distro == "humble":  # only Humble's spawner has --controller-type
            want += ["--controller-type", types_[name]]
        assert args == want
        condition = s.kwargs["condition"]
        if name == "joint_state_broadcaster":
            assert kind(condition) == "IfCondition"
            assert condition.args[0].args[0] == "joint_state_broadcaster"
        else:
            assert condition is None
    handlers = [e.args[0] for e in entities if kind(e) == "RegisterEventHandler"]
    assert [kind(h) for h in handlers] == ["OnProcessExit", "OnProcessExit"]
    assert [h.kwargs["target_action"] for h in handlers] == spawners
    values = {"controller_manager": "/controller_manager", "controller_manager_timeout": "30.0"}
    for h in handlers:
        check = h.kwargs["on_exit"]
        assert check(Exited(0), Context(values)) is None
        assert check(Exited(1), Context(values, shutdown=True)) is None  # Ctrl-C
        with pytest.raises(RuntimeError, match=r"controller_manager_timeout:=30\.0 s"):
            check(Exited(1), Context(values))
    (rviz,) = [n for n in nodes if n.kwargs["package"] == "rviz2"]
    assert rviz.kwargs["condition"].args[0].args[0] == "rviz"
    assert rviz.kwargs["arguments"][0] == "-d"
    assert f"{robot}_controller/rviz/{robot}.rviz" in files


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_controllers_yaml_where_the_spawner_reads_it(workdir: Path, robot: str) -> None:
    model, files = mock(workdir, robot)
    config = yaml.safe_load(file(files, "_controllers.yaml"))
    manager = config["controller_manager"]["ros__parameters"]
    broadcaster = config["joint_state_broadcaster"]["ros__parameters"]
    own = config[model.ros.controller_name]["ros__parameters"]
    assert broadcaster["type"] == manager["joint_state_broadcaster"]["type"] == \
        "joint_state_broadcaster/JointStateBroadcaster"
    assert own["type"] == manager[model.ros.controller_name]["type"]
    urdf = ET.fromstring(file(files, "_mock.urdf"))
    tag = {j.get("name") for j in urdf.findall("ros2_control/joint")}
    movable = {j.get("name") for j in urdf.findall("joint") if j.get("type") != "fixed"}
    extra = set(broadcaster.get("extra_joints", []))
    assert tag | extra == movable and not tag & extra
    if robot == "omnicar":
        assert len(extra) == 32  # the rollers


FOOTPRINT = re.compile(r"  <!-- A root without inertia.*?</joint>\n", re.S)


def _with_root_inertia(root: Path, robot: str) -> tuple[Any, dict[str, str], list[str]]:
    """The robot with the examples' inertia-free root link removed, as most vendor URDFs
    (and the real Mulinex) are: its model, mock files and warnings."""
    target = root / "root-inertia" / robot
    shutil.copytree(ROBOTS / robot, target, symlinks=True)
    xacro = target / "urdf" / f"{robot}.urdf.xacro"
    text = xacro.read_text(encoding="utf-8")
    assert FOOTPRINT.search(text)
    xacro.write_text(FOOTPRINT.sub("", text), encoding="utf-8")
    described, rendered = describe_and_render(target / "robot.yaml")
    assert rendered is not None and described.robot is not None
    warnings = [d.format(target) for d in described.diagnostics
                if d.severity is Severity.WARNING]
    return described.robot, {p: b.decode("utf-8") for p, b in rendered.files.items()}, warnings


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_mock_urdf_root_without_inertia(workdir: Path, robot: str) -> None:
    model, files, warnings = _with_root_inertia(workdir, robot)
    source = (ROBOTS / robot / "urdf" / f"{robot}.urdf.xacro").read_text(encoding="utf-8")
    line = source[:source.index('<link name="base_link">')].count("\n") + 1
    assert [w.split(": KDL")[0] for w in warnings if "<inertial>" in w] == [
        f"urdf/{robot}.urdf.xacro:{line}:3: link[base_link]: warning: the root link "
        "'base_link' has an <inertial>"]
    urdf = ET.fromstring(file(files, "_mock.urdf"))
    links = {e.get("name"): e for e in urdf.findall("link")}
    joints = urdf.findall("joint")
    children = {j.find("child").get("link") for j in joints}  # type: ignore[union-attr]
    (root,) = [n for n in links if n not in children]
    assert root == model.facts.root_link  # the controller's and odometry's frames unchanged
    assert links[root].find("inertial") is None
    (carrier,) = [j for j in joints if j.find("parent").get("link") == root  # type: ignore[union-attr]
                  and j.find("child").get("link") == f"{root}_inertia"]  # type: ignore[union-attr]
    assert carrier.get("type") == "fixed"
    original = ET.fromstring(model.facts.xml)
    inertial = next(e for e in original.findall("link") if e.get("name") == root).find("inertial")
    moved = links[f"{root}_inertia"].find("inertial")
    assert inertial is not None and moved is not None
    assert ET.tostring(moved, encoding="unicode").split() == \
        ET.tostring(inertial, encoding="unicode").split() or \
        [e.attrib for e in moved.iter()] == [e.attrib for e in inertial.iter()]
    assert set(links) == {e.get("name") for e in original.findall("link")} | {f"{root}_inertia"}


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("distro", DISTROS)
def test_package_xml_resolves_on_the_distro(workdir: Path, tmp_path: Path, distro: str,
                                            profile: str) -> None:
    robot = "omnicar"
    files = render(workdir, robot, distro, profile)
    (tmp_path / "package.xml").write_text(file(files, "/package.xml"), encoding="utf-8")
    package = catkin_pkg.package.parse_package(str(tmp_path / "package.xml"))
    package.validate()
    names = {d.name for d in [*package.build_depends, *package.exec_depends,
                              *package.test_depends, *package.buildtool_depends]}
    assert sorted(names - DISTRO_PACKAGES[distro] - {MESSAGES}) == []
    assert "pi3hat_hw_interface" not in names
    assert (GAZEBO_PACKAGE[distro] in names) == (profile == "gazebo")
    assert "joint_state_broadcaster" in {d.name for d in package.exec_depends}
    readme = file(files, "/README.md")
    if profile == "pi3hat":
        assert "pi3hat_hw_interface" in readme and "Pi3hat_robotic_systems" in readme


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_ros2_controllers_test_convention(workdir: Path, robot: str) -> None:
    model, files = mock(workdir, robot)
    controller = model.ros.controller_name
    load = file(files, f"/test/test_load_{controller}.cpp")
    assert f'cm.load_controller("{controller}", ' in load
    assert "controller_manager::ControllerManager cm(" in load
    cmake = file(files, "/CMakeLists.txt")
    testing = cmake[cmake.index("if(BUILD_TESTING)"):]
    assert f"ament_add_gmock(test_load_{controller} test/test_load_{controller}.cpp)" in testing
    assert f"add_launch_test(test/test_{robot}_bringup.py" in testing
    bringup = file(files, f"/test/test_{robot}_bringup.py")
    compile(bringup, "bringup", "exec", dont_inherit=True)
    urdf = ET.fromstring(file(files, "_mock.urdf"))
    for link in urdf.findall("link"):
        assert f'    "{link.get("name")}",\n' in bringup
    assert '"use_mock_hardware": "true"' in bringup


def test_a_root_link_without_inertia_gets_no_warning(workdir: Path) -> None:
    """The examples' base_footprint root (the fix the warning gives): nothing to say, and the
    mock URDF is the description's own tree."""
    described, files = _render(workdir, "skidsteer", "jazzy", "mock")
    assert [d for d in described.diagnostics if "<inertial>" in d.message] == []
    assert "base_link_inertia" not in file(files, "_mock.urdf")
