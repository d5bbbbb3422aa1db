"""generator/model/hardware.py (profiles, interface sets as rows, claims) and
generator/render/hardware_view.py (what the tags and the adapter's layout read)."""

from __future__ import annotations

from examples import robot, view

from generator.model import hardware as hw
from generator.render.hardware_view import command_groups, state_groups


def test_the_interface_set_rows_name_their_core_members() -> None:
    pi3hat, sim = hw.INTERFACE_SETS["pi3hat"], hw.INTERFACE_SETS["sim"]
    assert [(f.interface, f.member) for f in pi3hat.states("joint")] == [
        ("position", "position"), ("velocity", "velocity"), ("effort", "effort"),
        ("temperature", "temperature"), ("q_current", "current"),
        ("package_loss", "package_loss")]
    assert [f.member for f in pi3hat.states("second_encoder")] == [
        "second_encoder_position", "second_encoder_velocity"]
    assert [f.member for f in pi3hat.states("distributor")] == [
        "distributor_voltage", "distributor_current", "distributor_temperature"]
    assert [f.member for f in pi3hat.states("system")] == ["validity_loss", "cycle_duration"]
    assert [(f.interface, f.member) for f in pi3hat.commands(wheel=True)] == [
        ("position", "position"), ("velocity", "velocity"), ("effort", "effort"),
        ("kp_scale_value", "kp_scale"), ("kd_scale_value", "kd_scale")]
    assert sim.states("distributor") == () and sim.states("system") == ()
    assert [(f.interface, f.member) for f in sim.commands(wheel=True)] == [
        ("velocity", "velocity")]
    assert [(f.interface, f.member) for f in sim.commands(wheel=False)] == [
        ("effort", "sim_effort")]  # the core's PD law
    assert sim.sim and not pi3hat.sim


def test_claims_are_commands_then_states_in_kind_order() -> None:
    motors = (hw.Motor("w", True, False), hw.Motor("j", False, True))
    claims = hw.claims(hw.INTERFACE_SETS["pi3hat"], motors, ("d",))
    assert [c.full for c in claims if c.command] == [
        "w/position", "w/velocity", "w/effort", "w/kp_scale_value", "w/kd_scale_value",
        "j/position", "j/velocity", "j/effort", "j/kp_scale_value", "j/kd_scale_value"]
    states = [c.full for c in claims if not c.command]
    assert states[:6] == ["w/position", "w/velocity", "w/effort", "w/temperature",
                          "w/q_current", "w/package_loss"]
    assert states[12:] == ["j_second_encoder/position", "j_second_encoder/velocity",
                           "d/voltage", "d/current", "d/temperature",
                           "Pi3Hat/validity_loss", "Pi3Hat/cycle_duration"]
    sim = hw.claims(hw.INTERFACE_SETS["sim"], motors, ("d",))
    assert [c.full for c in sim] == ["w/velocity", "j/effort", "w/position", "w/velocity",
                                     "w/effort", "j/position", "j/velocity", "j/effort"]


def test_profiles_are_rows_with_flags() -> None:
    p = hw.PROFILES
    assert list(p) == ["pi3hat", "gazebo", "mock", "custom"]
    assert [n for n, x in p.items() if x.motor_table] == ["pi3hat"]
    assert [n for n, x in p.items() if x.mock_only] == ["mock"]
    assert [n for n, x in p.items() if x.custom_plugin] == ["custom"]
    assert [n for n, x in p.items() if x.gazebo] == ["gazebo"]
    assert all(x.bringup_needs and "{launch}" in x.bringup for x in p.values())
    assert p["gazebo"].exec_depends("gz_ros2_control/GazeboSimSystem") == (
        "gz_ros2_control", "ros_gz_bridge", "ros_gz_sim")
    assert p["pi3hat"].exec_depends(hw.PI3HAT_PLUGIN) == ()  # unreleased: the workspace's


def test_each_profile_reads_its_own_hardware_params() -> None:
    section = {"pi3hat": {"timeout_ns": 5, "request_attitude": True, "attitude_hz": 400.0},
               "custom": {"parameters": {"b": True, "a": 3}},
               "mock": {"calculate_dynamics": False, "disable_commands": True}}
    assert hw.PROFILES["pi3hat"].params(section) == (
        ("timeout_ns", "5"), ("request_attitude", "1"), ("attitude_hz", "400.0"))
    assert hw.PROFILES["custom"].params(section) == (("a", "3"), ("b", "true"))
    assert hw.PROFILES["mock"].params(section) == (("disable_commands", "true"),)
    assert hw.PROFILES["gazebo"].params(section) == ()


def test_the_adapter_layout_of_omniquad() -> None:
    groups = state_groups(robot("omniquad"), legs_checked=True)
    assert [(g.base, g.start, g.count, g.size, g.stride) for g in groups] == [
        ("kMotorStateBase", "0", "kNumMotors", 12, 6),
        ("kSecondEncoderStateBase", "kMotorStateBase + 6 * core::kNumMotors",
         "kNumSecondEncoders", 4, 2),
        ("kDistributorStateBase", "kSecondEncoderStateBase + 2 * core::kNumSecondEncoders",
         "kNumDistributors", 2, 3),
        ("kSystemStateBase", "kDistributorStateBase + 3 * core::kNumDistributors", "", 1, 2)]
    assert groups[-1].end == "kSystemStateBase + 2"
    assert [(f.member, f.offset, f.leg_check) for f in groups[0].fields][:2] == [
        ("position", 0, True), ("velocity", 1, False)]
    assert not any(f.leg_check for f in state_groups(robot("omniquad"), False)[0].fields)
    # the layout covers exactly the claimed interfaces
    v = view("omniquad")
    assert len(v.state_interfaces) == 6 * 12 + 2 * 4 + 3 * 2 + 2
    commands = command_groups(robot("omniquad"))
    assert [(g.base, g.start, g.size, g.motor) for g in commands] == [
        ("kWheelCommandBase", "0", 4, "i"),
        ("kJointCommandBase", "kWheelCommandBase + 4 * core::kNumWheels", 8,
         "core::kNumWheels + i")]
    # a wheel's effort command is not claimed (model/interface_use.py)
    assert len(v.command_interfaces) == 4 * 4 + 5 * 8


def test_the_adapter_layout_of_a_sim_robot() -> None:
    groups = view("skidsteer").hardware.state_groups
    assert [(g.base, g.stride) for g in groups] == [("kMotorStateBase", 3)]
    commands = view("skidsteer").hardware.command_groups
    assert [(g.size, [f.member for f in g.fields]) for g in commands] == [
        (4, ["velocity"]), (0, ["sim_effort"])]


def test_the_hardware_view_of_the_examples() -> None:
    omnicar, skid = view("omnicar").hardware, view("skidsteer").hardware
    assert (omnicar.profile, omnicar.interfaces, omnicar.mock_switch) == ("pi3hat", "pi3hat",
                                                                         True)
    assert [(b.profile, b.current) for b in skid.bringup] == [
        ("pi3hat", False), ("gazebo", True), ("mock", False), ("custom", False)]
    assert skid.bringup[1].command.startswith(
        "`ros2 launch skidsteer_controller skidsteer_control.launch.py sim_gazebo:=true`")
    assert [v.condition for v in omnicar.variants] == ["unless", "if"]
    assert omnicar.variants[0].tag.plugin == hw.PI3HAT_PLUGIN
    assert omnicar.variants[1].tag.plugin == hw.MOCK_PLUGIN
    assert skid.gazebo is not None and skid.clock_bridge
    assert skid.variants[0].tag.plugin == "ign_ros2_control/IgnitionSystem"  # Humble
