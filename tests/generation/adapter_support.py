"""Compiling a generated ros2_control adapter without ROS: the headers the suite writes per
package (messages, generate_parameter_library's parameters) and the compiler command.

The fixed ROS API (rclcpp, ros2_control, realtime_tools, pluginlib, std/geometry messages) is
written by hand in tests/cpp/ros_api/; what depends on the robot is written here from the
generated package's own inputs, the way rosidl and generate_parameter_library would:
  * <package>/msg/<snake>.hpp from the generated .msg files and from the definitions of the
    few std_msgs / geometry_msgs the adapter uses (rosidl_generator_cpp's struct shape:
    std::vector<T> for T[], std::string, nested messages),
  * <pkg>/<pkg>_parameters.hpp from src/<pkg>_parameters.yaml (namespace = the YAML root
    key; nested groups become nested structs; a `ParamListener` with get_params()/is_old()).
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from generator.base import naming

ROOT = Path(__file__).resolve().parents[2]
ROS_API = ROOT / "tests" / "cpp" / "ros_api"
FLAGS = ("-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror")
# The macro that selects the distro of the minimal API (hardware_interface/version.h), and the
# interfaces only the newer distro ships (ros_api/jazzy: control_msgs/srv/SetOdometry).
DISTROS = {"humble": (), "jazzy": ("-DROS_API_DISTRO_JAZZY", f"-I{ROS_API / 'jazzy'}")}

MSG_TYPES = {
    "bool": "bool", "byte": "std::uint8_t", "char": "std::uint8_t",
    "float32": "float", "float64": "double",
    "int8": "std::int8_t", "uint8": "std::uint8_t", "int16": "std::int16_t",
    "uint16": "std::uint16_t", "int32": "std::int32_t", "uint32": "std::uint32_t",
    "int64": "std::int64_t", "uint64": "std::uint64_t", "string": "std::string",
}
# The standard messages the adapter uses, as their .msg definitions (rosidl writes their
# headers the same way as the messages package's).
STANDARD_MESSAGES = {
    "std_msgs": {"Header": "builtin_interfaces/Time stamp\nstring frame_id", "Empty": "",
                 "UInt8": "uint8 data", "UInt64": "uint64 data",
                 "Float64": "float64 data"},
    "geometry_msgs": {"Vector3": "float64 x\nfloat64 y\nfloat64 z",
                      "Twist": "Vector3 linear\nVector3 angular",
                      "TwistStamped": "std_msgs/Header header\nTwist twist",
                      "Point": "float64 x\nfloat64 y\nfloat64 z",
                      "Quaternion": "float64 x\nfloat64 y\nfloat64 z\nfloat64 w",
                      "Pose": "Point position\nQuaternion orientation",
                      "PoseWithCovariance": "Pose pose\nfloat64[36] covariance",
                      "TwistWithCovariance": "Twist twist\nfloat64[36] covariance",
                      "Transform": "Vector3 translation\nQuaternion rotation",
                      "TransformStamped": "std_msgs/Header header\nstring child_frame_id\n"
                                          "Transform transform"},
    "nav_msgs": {"Odometry": "std_msgs/Header header\nstring child_frame_id\n"
                             "geometry_msgs/PoseWithCovariance pose\n"
                             "geometry_msgs/TwistWithCovariance twist"},
    "tf2_msgs": {"TFMessage": "geometry_msgs/TransformStamped[] transforms"},
}
PARAM_TYPES = {
    "bool": "bool", "double": "double", "int": "int64_t", "string": "std::string",
    "string_array": "std::vector<std::string>", "double_array": "std::vector<double>",
    "int_array": "std::vector<int64_t>", "bool_array": "std::vector<bool>",
}


def _type(kind: str, package: str) -> tuple[str, str | None]:
    """(C++ type, header to include) of a .msg field type."""
    if kind in MSG_TYPES:
        return MSG_TYPES[kind], None
    pkg, name = kind.split("/") if "/" in kind else (package, kind)
    return f"{pkg}::msg::{name}", f"{pkg}/msg/{naming.message_header(name)}"


def message_header(package: str, name: str, definition: str) -> str:
    """rosidl_generator_cpp's shape of a message: a struct with the fields and SharedPtrs."""
    fields, includes = [], set()
    for line in definition.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        kind, member = line.split()[:2]
        array = re.fullmatch(r"([^\[]+)\[(\d*)\]", kind)  # T[] or T[N]
        base, size = array.groups() if array else (kind, None)
        cpp, include = _type(base, package)
        includes |= {include} if include else set()
        fields.append(f"  std::vector<{cpp}> {member};" if size == ""
                      else f"  std::array<{cpp}, {size}> {member}{{}};" if size
                      else f"  {cpp} {member}{{}};")
    guard = f"ROS_API__{package.upper()}__MSG__{naming.message_header(name)[:-4].upper()}_HPP_"
    return "\n".join([
        f"// Written by tests/generation/adapter_support.py from {package}/msg/{name}.msg.",
        f"#ifndef {guard}", f"#define {guard}", "",
        "#include <array>", "#include <cstdint>", "#include <memory>", "#include <string>",
        "#include <vector>", "",
        *[f'#include "{i}"' for i in sorted(includes)], "",
        f"namespace {package}::msg", "{", f"struct {name}", "{",
        f"  using SharedPtr = std::shared_ptr<{name}>;",
        f"  using ConstSharedPtr = std::shared_ptr<const {name}>;",
        *fields, "};", f"}}  // namespace {package}::msg", "", f"#endif  // {guard}", ""])


def write_messages(package: str, messages: dict[str, str], out: Path) -> None:
    folder = out / package / "msg"
    folder.mkdir(parents=True, exist_ok=True)
    for name, definition in messages.items():
        (folder / naming.message_header(name)).write_text(
            message_header(package, name, definition), encoding="utf-8")


def _cpp_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "{" + ", ".join(_cpp_value(v) for v in value) + "}"
    return repr(value)


def _struct_name(key: str) -> str:
    return "".join(part[:1].upper() + part[1:] for part in key.split("_"))


def _members(group: dict[str, Any], indent: str) -> list[str]:
    out: list[str] = []
    for key, node in group.items():
        assert not key.startswith("__map_"), "parameter maps are not modelled here"
        if isinstance(node, dict) and "type" in node:
            cpp = PARAM_TYPES[node["type"]]
            default = node.get("default_value")
            value = "{}" if default is None else " = " + _cpp_value(
                float(default) if node["type"] == "double" else default)
            out.append(f"{indent}{cpp} {key}{value};")  # `= {...}`: as the library writes it
        else:
            out += [f"{indent}struct {_struct_name(key)}", f"{indent}{{",
                    *_members(node, indent + "  "), f"{indent}}} {key};"]
    return out


def parameters_header(definition: Path, values: dict[str, Any] | None = None) -> str:
    """generate_parameter_library's <pkg>_parameters.hpp shape: Params + ParamListener;
    `values` (top-level name -> value) stand for parameters a launch file would set."""
    data = yaml.safe_load(definition.read_text(encoding="utf-8"))
    ((namespace, root),) = data.items()
    for name, value in (values or {}).items():
        root[name]["default_value"] = value
    return "\n".join([
        f"// Written by tests/generation/adapter_support.py from {definition.name}.",
        "#pragma once", "", "#include <cstdint>", "#include <memory>", "#include <string>",
        "#include <vector>", "", '#include "rclcpp/rclcpp.hpp"', "",
        f"namespace {namespace}", "{", "struct Params", "{", *_members(root, "  "),
        "  rclcpp::Time __stamp;", "};", "",
        "class ParamListener", "{", "public:",
        "  template <typename NodeT>",
        '  explicit ParamListener(NodeT node, std::string const & prefix = "")',
        "  : logger_(node->get_logger()), prefix_(prefix)", "  {", "  }",
        "  Params get_params() const { return params_; }",
        "  bool is_old(Params const & other) const { return params_.__stamp.nanoseconds() != "
        "other.__stamp.nanoseconds(); }",
        "  void refresh_dynamic_parameters() {}", "",
        "private:", "  rclcpp::Logger logger_;", "  std::string prefix_;", "  Params params_;",
        "};", f"}}  // namespace {namespace}", ""])


@dataclass(frozen=True)
class Compiled:
    ok: bool
    log: str


def api_headers(package: Path, messages: Path, out: Path,
                values: dict[str, Any] | None = None) -> Path:
    """The per-package headers below `out` (returned, to put on the include path)."""
    name = package.name
    write_messages(messages.name, {m.stem: m.read_text(encoding="utf-8")
                                   for m in sorted((messages / "msg").glob("*.msg"))}, out)
    for standard, definitions in STANDARD_MESSAGES.items():
        write_messages(standard, definitions, out)
    (out / name).mkdir(parents=True, exist_ok=True)
    (out / name / f"{name}_parameters.hpp").write_text(
        parameters_header(package / "src" / f"{name}_parameters.yaml", values), encoding="utf-8")
    return out


def compile_adapter(package: Path, messages: Path, distro: str, work: Path) -> Compiled:
    """Compile src/<pkg>.cpp of a generated package against the minimal API of `distro`."""
    compiler = shutil.which("g++") or shutil.which("c++")
    if compiler is None:
        return Compiled(False, "no C++ compiler")
    include = api_headers(package, messages, work / "api")
    cmd = [compiler, *FLAGS, *DISTROS[distro], f"-I{ROS_API}", f"-I{include}",
           f"-I{package / 'include'}", "-c", str(package / "src" / f"{package.name}.cpp"),
           "-o", str(work / f"adapter-{distro}.o")]
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    return Compiled(done.returncode == 0, " ".join(cmd) + "\n" + done.stdout + done.stderr)


def messages_package(package: Path) -> str:
    """The messages package the adapter includes (from its header's includes)."""
    header = (package / "include" / package.name / f"{package.name}.hpp").read_text(
        encoding="utf-8")
    found = re.search(r'^#include "(\w+)/msg/joints_command\.hpp"', header, re.M)
    assert found, "the adapter header includes no JointsCommand message"
    return found.group(1)


SMOKE = ROOT / "tests" / "cpp" / "adapter_smoke" / "smoke.cpp"
SANITIZE = ("-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g", "-O0")


def run_adapter(package: Path, messages: Path, class_name: str, work: Path) -> Compiled:
    """Build the adapter with tests/cpp/adapter_smoke/smoke.cpp (sanitized, Jazzy API) and
    run it through init, configure, activate, 500 cycles and deactivate."""
    compiler = shutil.which("g++") or shutil.which("c++")
    if compiler is None:
        return Compiled(False, "no C++ compiler")
    include = api_headers(package, messages, work / "api")
    name = package.name
    binary = work / "smoke"
    cmd = [compiler, *FLAGS, *SANITIZE, *DISTROS["jazzy"], f"-I{ROS_API}", f"-I{include}",
           f"-I{package / 'include'}", f'-DADAPTER_HEADER="{name}/{name}.hpp"',
           f"-DADAPTER_CLASS={name}::{class_name}",
           f"-DMESSAGES_NS={messages_package(package)}::msg", str(SMOKE),
           str(package / "src" / f"{name}.cpp"), "-o", str(binary), "-pthread"]
    built = subprocess.run(cmd, capture_output=True, text=True, check=False)
    log = " ".join(cmd) + "\n" + built.stdout + built.stderr
    if built.returncode != 0:
        return Compiled(False, log)
    ran = subprocess.run([str(binary)], capture_output=True, text=True, check=False, timeout=120)
    return Compiled(ran.returncode == 0, log + ran.stdout + ran.stderr)


ODOMETRY = ROOT / "tests" / "cpp" / "adapter_smoke" / "odometry.cpp"
# The namespaces the odometry driver runs under, with the frames it must then find in ~/odom
# and in /tf alike (tf_frame_prefix "~": the controller's namespace).
ODOMETRY_RUNS = (("/", "odom", "{base}"), ("/robot1", "robot1/odom", "robot1/{base}"),
                 ("/fleet/robot2", "fleet/robot2/odom", "fleet/robot2/{base}"))


def run_odometry(package: Path, messages: Path, class_name: str, base_link: str,
                 posture_kinematics: bool, distro: str, work: Path) -> Compiled:
    """Build the adapter with tests/cpp/adapter_smoke/odometry.cpp (sanitized, tf_frame_prefix
    "~", odom_publish_rate 50 Hz) and run it under each of ODOMETRY_RUNS' namespaces."""
    compiler = shutil.which("g++") or shutil.which("c++")
    if compiler is None:
        return Compiled(False, "no C++ compiler")
    include = api_headers(package, messages, work / "api",
                          {"tf_frame_prefix": "~", "odom_publish_rate": 50.0})
    name = package.name
    binary = work / "odometry"
    cmd = [compiler, *FLAGS, *SANITIZE, *DISTROS[distro], f"-I{ROS_API}", f"-I{include}",
           f"-I{package / 'include'}", f'-DADAPTER_HEADER="{name}/{name}.hpp"',
           f"-DADAPTER_CLASS={name}::{class_name}", f"-DCORE_NS={name}::core",
           *(["-DPOSTURE_KINEMATICS"] if posture_kinematics else []), str(ODOMETRY),
           str(package / "src" / f"{name}.cpp"), "-o", str(binary), "-pthread"]
    built = subprocess.run(cmd, capture_output=True, text=True, check=False)
    log = " ".join(cmd) + "\n" + built.stdout + built.stderr
    if built.returncode != 0:
        return Compiled(False, log)
    ok = True
    for namespace, odom, base in ODOMETRY_RUNS:
        ran = subprocess.run([str(binary), namespace, odom, base.format(base=base_link)],
                             capture_output=True, text=True, check=False, timeout=120)
        ok = ok and ran.returncode == 0
        log += ran.stdout + ran.stderr
    return Compiled(ok, log)


CHAINED = ROOT / "tests" / "cpp" / "adapter_smoke" / "chained.cpp"
# A Jazzy release from 4.44 on: on_export_reference_interfaces() deprecated (the adapter still
# overrides it; ros2_control still calls it), on_export_reference_interfaces_list() added.
JAZZY_LATEST = (*DISTROS["jazzy"], "-DROS_API_JAZZY_MINOR=46")


def run_chained(package: Path, messages: Path, class_name: str, distro: str,
                work: Path) -> Compiled:
    """Build a chainable adapter with tests/cpp/adapter_smoke/chained.cpp (sanitized) for
    `distro` ("jazzy_latest": JAZZY_LATEST) and run it in chained mode, then not chained."""
    compiler = shutil.which("g++") or shutil.which("c++")
    if compiler is None:
        return Compiled(False, "no C++ compiler")
    include = api_headers(package, messages, work / "api")
    name = package.name
    core = package / "include" / name / "core"
    binary = work / "chained"
    joints = "inline constexpr bool kJoints = true;" in (core / "features.hpp").read_text(
        encoding="utf-8")
    cmd = [compiler, *FLAGS, *SANITIZE, *(JAZZY_LATEST if distro == "jazzy_latest"
                                          else DISTROS[distro]),
           f"-I{ROS_API}", f"-I{include}", f"-I{package / 'include'}",
           f'-DADAPTER_HEADER="{name}/{name}.hpp"', f"-DADAPTER_CLASS={name}::{class_name}",
           f"-DCORE_NS={name}::core",
           *(["-DPOSTURE_KINEMATICS"] if (core / "posture_kinematics.hpp").is_file() else []),
           *(["-DCHAINED_JOINT"] if joints else []), str(CHAINED),
           str(package / "src" / f"{name}.cpp"), "-o", str(binary), "-pthread"]
    built = subprocess.run(cmd, capture_output=True, text=True, check=False)
    log = " ".join(cmd) + "\n" + built.stdout + built.stderr
    if built.returncode != 0:
        return Compiled(False, log)
    ok = True
    for mode in ("chained", "topic"):
        ran = subprocess.run([str(binary), mode], capture_output=True, text=True, check=False,
                             timeout=120)
        ok = ok and ran.returncode == 0
        log += ran.stdout + ran.stderr
    return Compiled(ok, log)
