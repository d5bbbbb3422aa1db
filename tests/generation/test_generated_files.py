"""The committed generated files are what their consumers accept, and agree with each other.

package.xml (catkin_pkg), the pluginlib XML, the <ros2_control> xacro (expanded with the
real xacro and compared with the interfaces the adapter claims), the
generate_parameter_library definition (gpl_format.schema.json plus what JSON Schema cannot
say), the controller_manager config (its keys and types against that definition), the
provenance line of every file, the launch file and the clang-format cleanliness of the C++.
test_golden.py guarantees generated/ is what the examples render to.
"""

from __future__ import annotations

import ast
import json
import math
import re
import subprocess
import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Callable, Iterator
from functools import cache
from pathlib import Path
from typing import Any

import catkin_pkg.package
import jsonschema
import pytest
import yaml
from generation_support import (
    CLANG_FORMAT_STYLE,
    DESCRIPTIONS,
    GENERATED,
    MESSAGE_PACKAGES,
    ROBOT_NAMES,
    class_name,
    motors,
    package_dir,
    sim_interfaces,
)

from generator import __version__
from generator.render.output import MANIFEST
from generator.source.load import expand_urdf

GPL_SCHEMA = Path(__file__).with_name("gpl_format.schema.json")
DEPENDS = {"controller_interface", "hardware_interface", "pluginlib", "rclcpp",
           "rclcpp_lifecycle", "realtime_tools", "std_srvs", "generate_parameter_library"}
MOCK_PLUGIN = "mock_components/GenericSystem"
ALL_FILES = sorted(p.relative_to(GENERATED).as_posix() for p in GENERATED.rglob("*")
                   if p.is_file() and p.name != MANIFEST)
CPP_FILES = [f for f in ALL_FILES if f.endswith((".hpp", ".cpp", ".h"))]


def pkg(robot: str) -> str:
    return f"{robot}_controller"


def read(path: Path) -> str:
    return path.read_text(encoding="utf-8")


# --- generate_parameter_library definition -------------------------------------------------

Leaf = dict[str, Any]


@cache
def gpl(robot: str) -> dict[str, Any]:
    data = yaml.safe_load(read(package_dir(robot) / "src" / f"{pkg(robot)}_parameters.yaml"))
    assert isinstance(data, dict)
    return data


def leaves(node: dict[str, Any], path: tuple[str, ...] = ()) -> Iterator[tuple[tuple[str, ...],
                                                                            Leaf]]:
    """(key path, leaf) of every parameter of a gpl group, `__map_` segments kept."""
    for key, value in node.items():
        if isinstance(value, dict) and "type" in value:
            yield (*path, key), value
        elif isinstance(value, dict):
            yield from leaves(value, (*path, key))


def runtime_names(root: dict[str, Any]) -> dict[str, Leaf]:
    """ROS parameter name -> leaf (`__map_<key>` expanded by the default of <key>)."""
    by_path = dict(leaves(root))
    names: dict[str, Leaf] = {}
    for path, leaf in by_path.items():
        expanded: list[list[str]] = [[]]
        for i, segment in enumerate(path):
            if segment.startswith("__map_"):
                keys = map_keys(by_path, path[:i], segment.removeprefix("__map_"))
                expanded = [[*e, k] for e in expanded for k in keys]
            else:
                expanded = [[*e, segment] for e in expanded]
        for e in expanded:
            names[".".join(e)] = leaf
    return names


def map_keys(by_path: dict[tuple[str, ...], Leaf], scope: tuple[str, ...], key: str) -> list[str]:
    """The default of the string_array <key> in the enclosing scopes (innermost first)."""
    for depth in range(len(scope), -1, -1):
        leaf = by_path.get((*scope[:depth], key))
        if leaf is not None:
            assert leaf["type"] == "string_array", f"__map_{key}: {key} is not a string_array"
            return list(leaf.get("default_value", []))
    raise AssertionError(f"__map_{key}: no string_array parameter {key} in scope {scope}")


ELEMENT_TYPES: dict[str, type] = {"string": str, "double": float, "int": int, "bool": bool}


def value_problem(gpl_type: str, value: Any) -> str | None:
    """Why `value` is not of gpl type `gpl_type` as rclcpp sees it, or None.

    YAML `1` is an int: rclcpp rejects it for a double parameter, so ints and floats are
    kept apart exactly (and bool is not an int)."""
    base = re.sub(r"_fixed_\d+$", "", gpl_type)
    if base == "none":
        return None
    if base.endswith("_array"):
        if not isinstance(value, list):
            return f"{value!r} is not a list"
        items = [value_problem(base.removesuffix("_array"), v) for v in value]
        return next((p for p in items if p), None)
    expected = ELEMENT_TYPES[base]
    if type(value) is not expected:
        return f"{value!r} is a {type(value).__name__}, not a {expected.__name__} ({gpl_type})"
    return None


def args_of(spec: Any) -> list[Any]:
    return [] if spec is None else spec if isinstance(spec, list) else [spec]


def validator_problem(name: str, spec: Any, value: Any) -> str | None:
    """Whether `value` passes the gpl validator `name` with arguments `spec`."""
    a = args_of(spec)
    values = value if isinstance(value, list) else [value]
    size = len(value) if isinstance(value, list | str) else None
    checks: dict[str, Callable[[], bool]] = {
        "bounds<>": lambda: a[0] <= value <= a[1],
        "lt<>": lambda: value < a[0],
        "gt<>": lambda: value > a[0],
        "lt_eq<>": lambda: value <= a[0],
        "gt_eq<>": lambda: value >= a[0],
        "one_of<>": lambda: value in a[0],
        "fixed_size<>": lambda: size == a[0],
        "size_gt<>": lambda: size is not None and size > a[0],
        "size_lt<>": lambda: size is not None and size < a[0],
        "not_empty<>": lambda: bool(size),
        "unique<>": lambda: len(set(values)) == len(values),
        "subset_of<>": lambda: set(values) <= set(a[0]),
        "element_bounds<>": lambda: all(a[0] <= v <= a[1] for v in values),
        "lower_element_bounds<>": lambda: all(v >= a[0] for v in values),
        "upper_element_bounds<>": lambda: all(v <= a[0] for v in values),
    }
    return None if checks[name]() else f"{value!r} fails {name} {spec!r}"


def test_gpl_schema_is_a_valid_schema() -> None:
    jsonschema.Draft202012Validator.check_schema(json.loads(read(GPL_SCHEMA)))


GOOD_LEAF = {"type": "double", "default_value": 0.5, "description": "d", "read_only": False,
             "validation": {"gt<>": [0.0]}}


@pytest.mark.parametrize(("leaf", "valid"), [
    (GOOD_LEAF, True),
    ({"type": "string_array", "default_value": [], "validation": {"unique<>": None}}, True),
    ({"type": "int", "default_value": 3, "validation": {"bounds<>": [1, 5]}}, True),
    ({"type": "string_fixed_25", "default_value": "x"}, True),
    ({"type": "int_array_fixed_3", "default_value": [1, 2, 3]}, True),
    ({"type": "double"}, True),  # no default: a required parameter
    ({**GOOD_LEAF, "units": "m"}, False),  # unknown leaf key
    ({**GOOD_LEAF, "type": "float"}, False),  # unknown type
    ({**GOOD_LEAF, "default_value": "0.5"}, False),  # default of the wrong type
    ({"type": "int", "default_value": 0.5}, False),
    ({"type": "bool", "default_value": 1}, False),
    ({"type": "string_array", "default_value": ["a", 1]}, False),
    ({**GOOD_LEAF, "validation": {"positive<>": None}}, False),  # unknown validator
    ({**GOOD_LEAF, "validation": {"bounds<>": [0.0, 1.0], "gt<>": [0.0]}}, False),
    ({**GOOD_LEAF, "validation": {"bounds<>": [0.0]}}, False),  # arity
    ({**GOOD_LEAF, "validation": {"unique<>": None}}, False),  # array validator on a double
    ({"type": "string", "default_value": "a", "validation": {"gt<>": [0]}}, False),
    ({**GOOD_LEAF, "read_only": "yes"}, False),
])
def test_gpl_schema_accepts_and_rejects(leaf: dict[str, Any], valid: bool) -> None:
    errors = list(jsonschema.Draft202012Validator(json.loads(read(GPL_SCHEMA))).iter_errors(
        {"ns": {"group": {"p": leaf}}}))
    assert (not errors) is valid, [e.message for e in errors]


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_gpl_definition_is_valid(robot: str) -> None:
    definition = gpl(robot)
    validator = jsonschema.Draft202012Validator(json.loads(read(GPL_SCHEMA)))
    errors = [f"{'.'.join(map(str, e.absolute_path))}: {e.message}"
              for e in validator.iter_errors(definition)]
    assert errors == []
    assert list(definition) == [pkg(robot)]  # namespace = the package (adapter's ParamListener)
    problems = []
    for path, leaf in leaves(definition[pkg(robot)]):
        name = ".".join(path)
        checks = leaf.get("validation", {})
        for bounded in ("bounds<>", "element_bounds<>"):
            if bounded in checks and not checks[bounded][0] <= checks[bounded][1]:
                problems.append(f"{name}: {bounded} {checks[bounded]} is empty")
        if "default_value" not in leaf:
            continue
        problem = value_problem(leaf["type"], leaf["default_value"])
        if problem:
            problems.append(f"{name}: default_value {problem}")
            continue
        problems += [f"{name}: default_value {p}" for v, spec in checks.items()
                     if (p := validator_problem(v, spec, leaf["default_value"]))]
    assert problems == []
    runtime_names(definition[pkg(robot)])  # every __map_ names a string_array


SAFETY_PARAMETERS = {
    "safety.enabled": "bool", "safety.temp_warning_threshold": "double",
    "safety.temp_critical_threshold": "double", "safety.battery_min_voltage": "double",
    "safety.temp_recovery_hysteresis": "double", "safety.volt_recovery_hysteresis": "double",
    "safety.ema_window_samples": "int", "safety.critical_strategy": "string",
    "safety.damping_duration": "double", "safety.heartbeat_timeout": "double",
}


def seed_parameters(robot: str) -> dict[str, str]:
    """omni_controller's parameters (the seed's and today's) this robot must have -> gpl type."""
    d = DESCRIPTIONS[robot]
    drive = d["wheels"]["drive"]
    names = {"joints": "string_array", "distributor_names": "string_array",
             "second_encoder_joints": "string_array", "feet_type": "string",
             "input_frequency": "int", "BestEffort_QOS": "bool", "sim": "bool",
             "pub_odom": "bool", "pub_performance": "bool"}
    if drive != "none":
        for position in d["wheels"]["joints"]:
            names[f"wheel_joints.{position}"] = ("string_array" if drive == "differential"
                                                  else "string")  # one joint per wheel
        names |= {"wheel_rad": "double", "wheel_mode": "string", "twist_max_x": "double",
                  "twist_max_z": "double", "velocity_lpf.enabled": "bool",
                  "velocity_lpf.cutoff_freq": "double",
                  "safety.wheels_reference_timeout": "double"}
    if drive in ("mecanum", "omni"):
        names["twist_max_y"] = "double"
    if drive == "mecanum":
        names |= {"driveshaft_x": "double", "driveshaft_y": "double", "mecanum_angle": "double"}
    if drive == "differential":
        names["track_width"] = "double"
    if d["joints"]:
        names["safety.joints_reference_timeout"] = "double"
    for posture, cfg in d.get("postures", {}).items():  # rest_duration, joint_targets.J.q_rest
        names[f"{posture}_duration"] = "double"
        names |= {f"joint_targets.{j}.q_{posture}": "double" for j in cfg["joints"]}
    if d.get("safety", {}).get("enabled", True):
        names |= SAFETY_PARAMETERS
    if sim_interfaces(robot):
        names |= {"sim_kp": "double", "sim_kd": "double"}
    return names


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_gpl_has_every_seed_parameter_of_the_robot(robot: str) -> None:
    d = DESCRIPTIONS[robot]
    names = runtime_names(gpl(robot)[pkg(robot)])
    have = {name: names[name]["type"] for name in seed_parameters(robot) if name in names}
    assert have == seed_parameters(robot)
    defaults = {name: leaf.get("default_value") for name, leaf in names.items()}
    assert defaults["joints"] == d["joints"]
    assert defaults["distributor_names"] == d["distributors"]
    assert defaults["second_encoder_joints"] == d["second_encoder_joints"]
    assert defaults["feet_type"] == d["wheels"]["drive"]
    assert defaults["sim"] is sim_interfaces(robot)
    assert defaults["input_frequency"] == d["command"]["input_frequency"]
    assert defaults["BestEffort_QOS"] is d["command"]["best_effort_qos"]
    for position, joints in (d["wheels"].get("joints") or {}).items():
        assert defaults[f"wheel_joints.{position}"] == joints
    for axis, limit in (d["wheels"].get("twist_limits") or {}).items():
        if f"twist_max_{axis}" in names:
            assert defaults[f"twist_max_{axis}"] == float(limit)
    for posture, cfg in d.get("postures", {}).items():
        assert defaults[f"{posture}_duration"] == float(cfg["duration"])
        for joint, q in cfg["joints"].items():
            assert defaults[f"joint_targets.{joint}.q_{posture}"] == float(q), (posture, joint)
        for k, waypoint in enumerate(cfg.get("waypoints", []), start=1):
            assert defaults[f"{posture}_waypoint_{k}_duration"] == float(waypoint["duration"])
            for joint, q in waypoint["joints"].items():
                assert defaults[f"joint_targets.{joint}.q_{posture}_waypoint_{k}"] == float(q)
    for key, value in (d.get("safety") or {}).items():
        if key == "default_config":
            for joint, q in value.items():
                assert defaults[f"safety.default_config.{joint}.q"] == float(q)
        elif f"safety.{key}" in names:
            assert defaults[f"safety.{key}"] == value, key


ACCESS = re.compile(r"\b(?:params_?|next)\.([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*)(\s*\()?")


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_adapter_reads_only_defined_parameters(robot: str) -> None:
    """Every `params.x.y` of the adapter is a parameter (or group) of the gpl definition."""
    names = set(runtime_names(gpl(robot)[pkg(robot)]))
    groups = {".".join(n.split(".")[:i]) for n in names for i in range(1, n.count(".") + 1)}
    source = read(package_dir(robot) / "src" / f"{pkg(robot)}.cpp")
    used = set()
    for path, call in ACCESS.findall(source):
        parts = path.split(".")
        if call or parts[-1] in ("size", "empty", "at", "begin", "end"):
            parts = parts[:-1]  # a method of the field
        if parts:
            used.add(".".join(parts))
    assert used, "no parameter access found"
    assert sorted(used - names - groups) == []


# --- controller_manager configuration ------------------------------------------------------

@cache
def config(robot: str) -> dict[str, Any]:
    data = yaml.safe_load(read(package_dir(robot) / "config" / f"{robot}_controllers.yaml"))
    assert isinstance(data, dict)
    return data


def flatten(node: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in node.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out |= flatten(value, name + ".")
        else:
            out[name] = value
    return out


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_config_matches_the_parameter_definition(robot: str) -> None:
    d = DESCRIPTIONS[robot]
    controller = d["ros"]["controller_name"]
    data = config(robot)
    assert set(data) == {"controller_manager", "joint_state_broadcaster", controller}
    manager = data["controller_manager"]["ros__parameters"]
    assert type(manager["update_rate"]) is int
    assert manager["update_rate"] == d["ros"]["update_rate"]
    plugin = f"{pkg(robot)}/{class_name(robot)}"
    assert manager[controller] == {"type": plugin}
    assert list(data[controller]) == ["ros__parameters"]

    # `type` in the controller's own section is read by the spawner's --param-file, not
    # declared by the controller
    values = flatten(data[controller]["ros__parameters"])
    assert values.pop("type") == plugin
    names = runtime_names(gpl(robot)[pkg(robot)])
    assert sorted(set(values) - set(names)) == []
    required = sorted(n for n, leaf in names.items() if "default_value" not in leaf)
    assert sorted(set(required) - set(values)) == []
    problems = []
    for name, value in values.items():
        leaf = names[name]
        problem = value_problem(leaf["type"], value)
        if problem:
            problems.append(f"{name}: {problem}")
            continue
        problems += [f"{name}: {p}" for v, spec in leaf.get("validation", {}).items()
                     if (p := validator_problem(v, spec, value))]
        if "default_value" in leaf and leaf["default_value"] != value:
            problems.append(f"{name}: {value!r} differs from the default "
                            f"{leaf['default_value']!r}")
    assert problems == []


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_config_has_no_untyped_empty_lists(robot: str) -> None:
    values = flatten(config(robot)[DESCRIPTIONS[robot]["ros"]["controller_name"]]
                     ["ros__parameters"])
    assert sorted(name for name, value in values.items() if value == []) == []


# --- package.xml, pluginlib, xacro, launch -------------------------------------------------

@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_package_xml(robot: str) -> None:
    package = catkin_pkg.package.parse_package(str(package_dir(robot) / "package.xml"))
    package.validate()
    described = DESCRIPTIONS[robot]
    depends = DEPENDS | {described["ros"]["messages"]["package"]}
    if described.get("safety", {}).get("enabled") or \
            described["wheels"].get("kinematics") == "posture":
        depends |= {"std_msgs"}  # ~/safety_state, the heartbeat, ~/ill_conditioned_cycles
    if described["wheels"]["drive"] != "none":
        depends |= {"geometry_msgs"}  # ~/twist_cmd, ~/odom, ~/debug/limited_twist
        depends |= {"std_msgs"}  # ~/debug/saturation_scale
    if described.get("publish", {}).get("odometry") == "pose":
        # ~/odom as nav_msgs/Odometry, /tf, ~/set_odometry (control_msgs: the package is in
        # both distros, its SetOdometry only in Jazzy's), ~/reset_odometry (std_srvs)
        depends |= {"nav_msgs", "tf2_msgs", "control_msgs"}
    assert package.name == pkg(robot)
    assert package.package_format == 3
    assert package.get_build_type() == "ament_cmake"
    assert {d.name for d in package.buildtool_depends} == {"ament_cmake"}
    assert {d.name for d in package.build_depends} == depends
    assert {d.name for d in package.build_export_depends} == depends
    assert depends | {"controller_manager", "launch", "launch_ros"} <= \
        {d.name for d in package.exec_depends}
    # the core's gtest, test_load_<controller> (gmock) and the launch_testing bringup test
    assert {d.name for d in package.test_depends} == {
        "ament_cmake_gtest", "ament_cmake_gmock", "ament_index_python", "controller_manager",
        "controller_manager_msgs", "launch_testing", "launch_testing_ament_cmake", "rclpy",
        "sensor_msgs", "tf2_ros_py"}
    assert DESCRIPTIONS[robot]["description"] in package.description


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_every_included_interface_package_is_a_dependency(robot: str) -> None:
    """A message or service header included by the adapter comes from a declared package (in
    package.xml and in CMake's THIS_PACKAGE_DEPENDS), not through another one's dependencies."""
    root = package_dir(robot)
    sources = [*root.glob("src/*.cpp"), *root.glob("include/**/*.hpp")]
    included = {m for f in sources for m in re.findall(
        r'#include "(\w+)/(?:msg|srv)/', f.read_text(encoding="utf-8"))}
    package = catkin_pkg.package.parse_package(str(root / "package.xml"))
    cmake = (root / "CMakeLists.txt").read_text(encoding="utf-8")
    listed = re.search(r"set\(THIS_PACKAGE_DEPENDS\n(.*?)\)", cmake, re.DOTALL)
    assert listed is not None
    assert included and included <= {d.name for d in package.build_depends}
    assert included <= set(listed.group(1).split())


@pytest.mark.parametrize("package", MESSAGE_PACKAGES)
def test_message_package_xml(package: str) -> None:
    parsed = catkin_pkg.package.parse_package(str(GENERATED / package / "package.xml"))
    parsed.validate()
    assert parsed.name == package
    assert {d.name for d in parsed.buildtool_depends} == {"ament_cmake",
                                                          "rosidl_default_generators"}
    assert "rosidl_default_runtime" in {d.name for d in parsed.exec_depends}
    assert [g.name for g in parsed.member_of_groups] == ["rosidl_interface_packages"]
    cmake = read(GENERATED / package / "CMakeLists.txt")
    messages = sorted(p.name for p in (GENERATED / package / "msg").iterdir())
    assert sorted(re.findall(r'"msg/(\w+\.msg)"', cmake)) == messages


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_pluginlib_description(robot: str) -> None:
    root = ET.parse(package_dir(robot) / f"{pkg(robot)}.xml").getroot()
    assert (root.tag, root.attrib) == ("library", {"path": pkg(robot)})
    classes = root.findall("class")
    assert len(classes) == 1 and len(root) == 1
    assert classes[0].attrib == {
        "name": f"{pkg(robot)}/{class_name(robot)}",
        "type": f"{pkg(robot)}::{class_name(robot)}",
        # the controller_manager loads a chainable controller through its chainable loader only
        "base_class_type": "controller_interface::ChainableControllerInterface"
        if robot == "omnicar" else "controller_interface::ControllerInterface",
    }
    header = read(package_dir(robot) / "include" / pkg(robot) / f"{pkg(robot)}.hpp")
    source = read(package_dir(robot) / "src" / f"{pkg(robot)}.cpp")
    base = classes[0].attrib["base_class_type"]
    assert f"class {class_name(robot)} : public {base}\n" in header
    assert re.search(rf"PLUGINLIB_EXPORT_CLASS\(\s*{pkg(robot)}::{class_name(robot)},\s*{base}\)",
                     source)
    assert (classes[0].findtext("description") or "").strip()
    cmake = read(package_dir(robot) / "CMakeLists.txt")
    assert f"pluginlib_export_plugin_description_file(controller_interface {pkg(robot)}.xml)" \
        in cmake
    assert f"add_library({pkg(robot)} SHARED" in cmake  # library path = the library target


def claimed(robot: str, array: str) -> list[str]:
    source = read(package_dir(robot) / "src" / f"{pkg(robot)}.cpp")
    found = re.search(r"constexpr std::array<const char \*, (\d+)> " + array +
                      r"\{\{(.*?)\}\};", source, flags=re.DOTALL)
    assert found, f"{array} not found"
    names = re.findall(r'"([^"\\]*)"', found[2])
    assert len(names) == int(found[1])
    return names


def expand_ros2_control(robot: str, tmp_path: Path, mock: bool) -> ET.Element:
    wrapper = tmp_path / f"wrapper_{mock}.urdf.xacro"
    macro = package_dir(robot) / "urdf" / f"{robot}.ros2_control.xacro"
    wrapper.write_text(
        '<?xml version="1.0"?>\n<robot name="wrapper" xmlns:xacro="http://www.ros.org/wiki/'
        f'xacro">\n  <xacro:include filename="{macro}"/>\n'
        f'  <xacro:{robot}_ros2_control use_mock_hardware="{str(mock).lower()}"/>\n</robot>\n',
        encoding="utf-8")
    return ET.fromstring(expand_urdf(wrapper, {}, {pkg(robot): package_dir(robot)}))


PROFILE_PLUGINS = {("pi3hat", "humble"): "pi3hat_hw_interface/MoteusPi3Hat_Interface",
                   ("pi3hat", "jazzy"): "pi3hat_hw_interface/MoteusPi3Hat_Interface",
                   ("gazebo", "humble"): "ign_ros2_control/IgnitionSystem",  # skidsteer
                   ("gazebo", "jazzy"): "gz_ros2_control/GazeboSimSystem"}  # kiwi


@pytest.mark.parametrize("mock", [True, False], ids=["mock", "hardware"])
@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_ros2_control_xacro_provides_what_the_adapter_claims(
        robot: str, mock: bool, tmp_path: Path) -> None:
    """The committed macro; test_hardware_tags.py checks every profile against the software
    that reads it."""
    d = DESCRIPTIONS[robot]
    root = expand_ros2_control(robot, tmp_path, mock)
    systems = root.findall("ros2_control")
    assert len(systems) == 1
    system = systems[0]
    assert system.attrib == {"name": d["hardware"]["system_name"], "type": "system"}
    plugins = [p.text for p in system.iter("plugin")]
    distro = d.get("ros", {}).get("distro", "jazzy")  # the schema default
    profile = (d["hardware"]["profile"], distro)
    assert plugins == [MOCK_PLUGIN if mock else PROFILE_PLUGINS[profile]]
    # the macro adds a joint for each distributor the URDF lacks (the pi3hat profile's tag
    # has them as <joint>s), and the Gazebo system plugin in the gazebo profile
    others = Counter(child.tag for child in root if child.tag != "ros2_control")
    expected = Counter()
    if not mock and d["hardware"]["profile"] == "pi3hat":
        expected = Counter({"link": len(d["distributors"]), "joint": len(d["distributors"])})
    if not mock and d["hardware"]["profile"] == "gazebo":
        expected = Counter({"gazebo": 1})
    assert others == expected
    joints = sorted(j.attrib["name"] for j in system.findall("joint"))
    with_distributors = not mock and d["hardware"]["profile"] == "pi3hat"
    assert joints == sorted(motors(robot) + (d["distributors"] if with_distributors else []))
    if not mock:
        return
    commands, states = [], []
    for component in system:
        if component.tag == "hardware":
            continue
        assert component.tag in ("joint", "gpio"), component.tag
        for interface in component:
            full = f"{component.attrib['name']}/{interface.attrib['name']}"
            if interface.tag == "command_interface":
                commands.append(full)
            else:
                assert interface.tag == "state_interface", interface.tag
                states.append(full)
                initial = [p.text for p in interface.findall("param")
                           if p.attrib == {"name": "initial_value"}]
                assert len(initial) == 1 and math.isfinite(float(initial[0] or "nan")), full
    assert Counter(commands) == Counter(claimed(robot, "kCommandInterfaces"))
    assert Counter(states) == Counter(claimed(robot, "kStateInterfaces"))


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_launch_file(robot: str) -> None:
    path = package_dir(robot) / "launch" / f"{robot}_control.launch.py"
    source = read(path)
    compile(source, str(path), "exec", dont_inherit=True)  # Python syntax
    tree = ast.parse(source, str(path))
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    entry = functions["generate_launch_description"]
    assert not (entry.args.args or entry.args.posonlyargs or entry.args.kwonlyargs)
    strings = {n.value for n in ast.walk(tree)
               if isinstance(n, ast.Constant) and isinstance(n.value, str)}
    config_file = f"config/{robot}_controllers.yaml"
    assert {pkg(robot), DESCRIPTIONS[robot]["ros"]["controller_name"], config_file} <= strings
    assert (package_dir(robot) / config_file).is_file()


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_run_time_packages_are_exec_depends(robot: str) -> None:
    package = catkin_pkg.package.parse_package(str(package_dir(robot) / "package.xml"))
    tree = ast.parse(read(package_dir(robot) / "launch" / f"{robot}_control.launch.py"))
    used = {str(k.value.value) for n in ast.walk(tree) if isinstance(n, ast.Call)
            for k in n.keywords if k.arg == "package" and isinstance(k.value, ast.Constant)}
    manager = config(robot)["controller_manager"]["ros__parameters"]
    used |= {v["type"].split("/")[0] for v in manager.values() if isinstance(v, dict)}
    assert sorted(used - {d.name for d in package.exec_depends} - {pkg(robot)}) == []


# --- every file ----------------------------------------------------------------------------

def provenance(rel: str) -> str:
    folder = rel.split("/", 1)[0]
    source = f"the {folder} message definitions" if folder in MESSAGE_PACKAGES \
        else f"robots/{folder}/robot.yaml"
    return f"Generated by mulinex-gen {__version__} from {source} — do not edit."


def comment(rel: str, text: str) -> str:
    name = rel.rsplit("/", 1)[-1]
    if name.endswith((".hpp", ".cpp", ".h")):
        return f"// {text}"
    if name.endswith((".xml", ".xacro", ".urdf", ".svg", ".md")):
        return f"<!-- {text} -->"
    assert name.endswith((".yaml", ".py", ".msg", ".txt", ".rviz")) or name == ".clang-format", name
    return f"# {text}"


@pytest.mark.parametrize("rel", ALL_FILES)
def test_provenance_line(rel: str) -> None:
    lines = read(GENERATED / rel).splitlines()
    expected = comment(rel, provenance(rel))
    assert expected in lines[:3], lines[:3]
    before = lines[:lines.index(expected)]
    assert all(re.fullmatch(r"<\?.*\?>", line) for line in before), before  # XML declarations


@pytest.mark.parametrize("folder", [*ROBOT_NAMES, *MESSAGE_PACKAGES])
def test_manifest_names_the_generator(folder: str) -> None:
    manifest = json.loads(read(GENERATED / folder / MANIFEST))
    assert (manifest["generator"], manifest["version"]) == ("mulinex-gen", __version__)


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_package_clang_format_is_the_repository_style(robot: str) -> None:
    lines = read(package_dir(robot) / ".clang-format").splitlines(keepends=True)
    assert "".join(lines[1:]) == read(CLANG_FORMAT_STYLE)


@cache
def clang_format() -> str:
    import clang_format as wheel

    return str(wheel.get_executable("clang-format"))


@pytest.mark.parametrize("rel", CPP_FILES)
def test_cpp_is_clang_format_clean(rel: str) -> None:
    result = subprocess.run(
        [clang_format(), f"--style=file:{CLANG_FORMAT_STYLE}", "--dry-run", "-Werror",
         str(GENERATED / rel)], capture_output=True, text=True, check=False, timeout=60)
    assert (result.returncode, result.stdout, result.stderr) == (0, "", "")
