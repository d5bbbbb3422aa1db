"""Names: which user names are legal where, and every derived name, computed once here.

Joint, distributor and system names end up as ROS names (interfaces `joint/position`),
as C++ identifiers (index constants), in XML, YAML and CMake; they are restricted to a
conservative identifier alphabet so that they are inert in every one of those languages.
"""

from __future__ import annotations

import keyword
import re
from functools import lru_cache

IDENTIFIER = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
SNAKE = re.compile(r"^[a-z][a-z0-9]*(_[a-z0-9]+)*$")
MAX_NAME = 64

CPP_KEYWORDS = frozenset(
    """alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t
    char16_t char32_t class compl concept const consteval constexpr constinit const_cast
    continue co_await co_return co_yield decltype default delete do double dynamic_cast else
    enum explicit export extern false float for friend goto if inline int long mutable
    namespace new noexcept not not_eq nullptr operator or or_eq private protected public
    register reinterpret_cast requires return short signed sizeof static static_assert
    static_cast struct switch template this thread_local throw true try typedef typeid
    typename union unsigned using virtual void volatile wchar_t while xor xor_eq
    final override import module NULL EOF assert errno std""".split()  # noqa: SIM905
)
# Names used by the generated code itself; a user name equal to one would shadow it.
RESERVED = frozenset({"kNumWheels", "kNumJoints", "kNumMotors", "Core", "State", "Params"})


def identifier_problem(name: str) -> str | None:
    """Why `name` cannot be used as a joint/distributor name, or None if it can."""
    if len(name) > MAX_NAME:
        return f"is longer than {MAX_NAME} characters"
    if not IDENTIFIER.fullmatch(name):  # fullmatch: `$` would accept a final newline
        return ("must start with a letter and contain only letters, digits and underscores "
                "(it becomes a ROS interface name and a C++ identifier)")
    if "__" in name:
        return "must not contain a double underscore (reserved in C++ and ROS names)"
    if name in CPP_KEYWORDS or name in RESERVED or keyword.iskeyword(name):
        return "is a C++ or Python keyword (or a name the generated code uses)"
    return None


def robot_name_problem(name: str) -> str | None:
    """Why `name` cannot name a robot (package `<name>_controller`), or None."""
    if not SNAKE.fullmatch(name):
        return "must be lower snake_case, e.g. my_robot"
    if name in CPP_KEYWORDS or keyword.iskeyword(name) or keyword.issoftkeyword(name):
        return "is a C++ or Python keyword; it becomes a C++ namespace and a Python module"
    return None


def controller_package(robot: str) -> str:
    return f"{robot}_controller"


def class_name(robot: str) -> str:
    """`omni_quad` -> `OmniQuadController`."""
    return "".join(part.capitalize() for part in robot.split("_")) + "Controller"


def header_guard(package: str, file: str) -> str:
    """`omniquad_controller`, `core.hpp` -> `OMNIQUAD_CONTROLLER__CORE_HPP_` (ROS 2 style)."""
    stem = file.replace(".", "_").replace("/", "__")
    return f"{package}__{stem}_".upper()


@lru_cache(maxsize=128)  # a run asks for the same few message names for every robot
def message_header(message: str) -> str:
    """rosidl's C++ header name of a message: `JointsStates` -> `joints_states.hpp`, `UInt8` ->
    `u_int8.hpp`, `TFMessage` -> `tf_message.hpp` (rosidl_pycommon's
    convert_camel_case_to_lower_case_underscore: an underscore before a capital that starts a
    lower-case run, and between a lower-case letter or digit and a capital)."""
    snake = re.sub(r"(.)([A-Z][a-z]+)", r"\1_\2", message)
    snake = re.sub(r"([a-z0-9])([A-Z])", r"\1_\2", snake)
    return f"{snake.lower()}.hpp"


def plugin_type(robot: str) -> str:
    """The pluginlib class name used as `type:` in the controller_manager YAML."""
    return f"{controller_package(robot)}/{class_name(robot)}"
