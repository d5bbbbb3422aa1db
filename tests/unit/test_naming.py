"""generator/base/naming.py: which names are legal, and every derived name."""

from __future__ import annotations

import pytest

from generator.base import naming


@pytest.mark.parametrize("name", ["LF_HFE", "joint1", "a", "A_b_C"])
def test_identifiers_that_are_legal(name: str) -> None:
    assert naming.identifier_problem(name) is None


@pytest.mark.parametrize(("name", "starts"), [
    ("1joint", "must start with a letter"),
    ("joint-1", "must start with a letter"),
    ("joint\n", "must start with a letter"),
    ("LF__HFE", "must not contain a double underscore"),
    ("class", "is a C++ or Python keyword"),
    ("lambda", "is a C++ or Python keyword"),
    ("kNumWheels", "is a C++ or Python keyword"),
    ("x" * 65, "is longer than 64 characters"),
])
def test_identifiers_that_are_refused(name: str, starts: str) -> None:
    problem = naming.identifier_problem(name)
    assert problem is not None and problem.startswith(starts)


def test_the_longest_identifier_is_legal() -> None:
    assert naming.identifier_problem("x" * 64) is None


@pytest.mark.parametrize(("name", "problem"), [
    ("my_robot", None),
    ("omniquad2", None),
    ("MyRobot", "must be lower snake_case, e.g. my_robot"),
    ("my__robot", "must be lower snake_case, e.g. my_robot"),
    ("_robot", "must be lower snake_case, e.g. my_robot"),
    ("delete", "is a C++ or Python keyword; it becomes a C++ namespace and a Python module"),
    ("match", "is a C++ or Python keyword; it becomes a C++ namespace and a Python module"),
])
def test_robot_names(name: str, problem: str | None) -> None:
    assert naming.robot_name_problem(name) == problem


def test_derived_names() -> None:
    assert naming.controller_package("omni_quad") == "omni_quad_controller"
    assert naming.class_name("omni_quad") == "OmniQuadController"
    assert naming.class_name("skidsteer") == "SkidsteerController"
    assert naming.plugin_type("omni_quad") == "omni_quad_controller/OmniQuadController"
    assert naming.header_guard("omniquad_controller", "core/params.hpp") == \
        "OMNIQUAD_CONTROLLER__CORE__PARAMS_HPP_"
    assert naming.header_guard("omniquad_controller", "core.hpp") == \
        "OMNIQUAD_CONTROLLER__CORE_HPP_"


@pytest.mark.parametrize(("message", "header"), [
    ("JointsStates", "joints_states.hpp"),
    ("OmniMulinexCommand", "omni_mulinex_command.hpp"),
    ("Counter", "counter.hpp"),
    # As rosidl_generator_cpp names them (the headers of the ROS 2 Jazzy wheels, tf2_msgs'):
    ("UInt8", "u_int8.hpp"),
    ("UInt64", "u_int64.hpp"),
    ("Float64", "float64.hpp"),
    ("TwistStamped", "twist_stamped.hpp"),
    ("TFMessage", "tf_message.hpp"),
])
def test_message_headers(message: str, header: str) -> None:
    assert naming.message_header(message) == header
