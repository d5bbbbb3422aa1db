"""generator/render/view.py: what the templates read, with exact values for the examples."""

from __future__ import annotations

from examples import view


def test_names_of_the_package() -> None:
    v = view("omniquad")
    assert (v.robot, v.package, v.class_name, v.namespace) == (
        "omniquad", "omniquad_controller", "OmniquadController", "omniquad_controller")
    assert v.plugin_type == "omniquad_controller/OmniquadController"
    assert v.guards["core/robot.hpp"] == "OMNIQUAD_CONTROLLER__CORE__ROBOT_HPP_"


def test_the_drive_flags() -> None:
    flags = {n: (view(n).drive, view(n).features.twist, view(n).features.lateral,
                 view(n).grouped_positions) for n in ("omnicar", "quadruped", "skidsteer")}
    assert flags == {"omnicar": ("mecanum", True, True, False),
                     "quadruped": ("none", False, False, False),
                     "skidsteer": ("differential", True, False, True)}


def test_motors_are_the_wheels_then_the_joints() -> None:
    v = view("omniquad")
    assert [m.name for m in v.wheels] == ["LF_WHEEL_JNT", "LH_WHEEL_JNT", "RF_WHEEL_JNT",
                                          "RH_WHEEL_JNT"]
    assert [m.index for m in v.motors] == list(range(12))
    assert v.motors[:4] == v.wheels and v.motors[4:] == v.joints
    assert len(v.joints) == 8


def test_claimed_interfaces() -> None:
    v = view("omnicar")  # 4 wheels, one distributor, pi3hat interfaces
    assert len(v.command_interfaces) == 4 * 4  # no wheel effort (model/interface_use.py)
    assert len(v.state_interfaces) == 4 * 6 + 3 + 2
    assert v.command_interfaces[0].full == "LF_WHEEL_JNT/position"
    assert v.state_interfaces[-1].full == "Pi3Hat/cycle_duration"
    s = view("skidsteer")  # sim interfaces: wheels velocity
    assert [i.full for i in s.command_interfaces] == [
        "left_front_wheel_joint/velocity", "left_rear_wheel_joint/velocity",
        "right_front_wheel_joint/velocity", "right_rear_wheel_joint/velocity"]
    assert s.motor_state_names == ("position", "velocity", "effort")
    assert s.features.sim and not s.features.telemetry


def test_core_concepts_follow_the_features() -> None:
    common = ("features", "robot", "params", "state_machine", "counters", "measured_state")
    assert view("skidsteer").core_concepts == (
        *common, "kinematics", "motion_limits", "twist_filter", "wheel_saturation",
        "wheel_commands", "config", "sim_effort")
    assert view("quadruped").core_concepts == (
        *common, "references", "trajectory", "postures", "safety", "config")
    assert view("omniquad").core_tests == (
        "state_machine", "measured_state", "config", "kinematics", "posture_kinematics", "twist",
        "wheel_saturation", "wheel_modes", "references", "postures", "safety", "odometry")
    assert "odometry" not in view("skidsteer").core_tests  # a twist ~/odom: no pose odometry


def test_the_parameter_tree_nests_the_dotted_names() -> None:
    v = view("omnicar")
    keys = [n.key for n in v.parameter_tree]
    assert keys[:3] == ["wheel_joints", "joints", "distributor_names"]
    safety = next(n for n in v.parameter_tree if n.key == "safety")
    assert safety.param is None
    assert [c.key for c in safety.children][:2] == ["wheels_reference_timeout", "enabled"]
