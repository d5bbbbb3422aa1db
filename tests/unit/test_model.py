"""The four example robots validate, and their models hold exactly the described values."""

from __future__ import annotations

from pathlib import Path

import pytest
from examples import EXAMPLES

from generator.base.diagnostics import Severity
from generator.model.drives import DifferentialGeometry, MecanumGeometry
from generator.model.robot import (
    Odometry,
    Posture,
    Robot,
    Safety,
    Segment,
    TwistFilter,
    TwistLimits,
    Wheel,
)
from generator.pipeline import describe

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = ROOT / "robots"
MECANUM_WHEELS = (
    Wheel("LF", "LF_WHEEL_JNT", True),
    Wheel("LH", "LH_WHEEL_JNT", True),
    Wheel("RF", "RF_WHEEL_JNT", False),
    Wheel("RH", "RH_WHEEL_JNT", False),
)
LEGS = ("LF", "LH", "RF", "RH")


def model(name: str) -> Robot:
    result = describe(ROBOTS / name)
    problems = [d.format(ROOT) for d in result.diagnostics
                if d.severity in (Severity.ERROR, Severity.WARNING)]
    assert problems == []
    assert result.ok and result.robot is not None
    return result.robot


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_validates(name: str) -> None:
    robot = model(name)
    assert robot.name == name
    assert robot.source == ROBOTS / name / "robot.yaml"
    assert robot.source_label == f"robots/{name}/robot.yaml"
    assert robot.facts.root_link == "base_footprint"  # the inertia-free root above base_link
    assert robot.facts.robot_name == name
    # motors: every wheel, then every joint, each with its own URDF fact
    assert [m.name for m in robot.motors] == [*robot.wheels.joints, *robot.joints]
    assert [m.role for m in robot.motors] == (
        ["wheel"] * len(robot.wheels.wheels) + ["joint"] * len(robot.joints))
    assert all(m.urdf.name == m.name for m in robot.motors)
    assert [m.name for m in robot.motors if m.second_encoder] == list(
        robot.second_encoder_joints)


def test_omnicar() -> None:
    r = model("omnicar")
    assert r.description == "Mulinex mecanum car (modelled rollers, right wheels mirrored)"
    assert r.urdf.file == ROBOTS / "omnicar/urdf/omnicar.urdf.xacro"
    assert dict(r.urdf.args) == {}
    assert dict(r.urdf.packages) == {}
    assert r.urdf.base_link == "base_link"
    assert (r.ros.distro, r.ros.controller_name, r.ros.update_rate, r.ros.messages_package) == (
        "jazzy", "omni_controller", 500, "pi3hat_moteus_int_msgs")
    h = r.hardware
    assert (h.profile, h.interfaces, h.system_name, h.sim, h.plugin) == (
        "pi3hat", "pi3hat", "Pi3Hat", False, "pi3hat_hw_interface/MoteusPi3Hat_Interface")
    assert [(m.joint, m.id, m.bus) for m in h.motors] == [
        ("LF_WHEEL_JNT", 1, 3), ("LH_WHEEL_JNT", 4, 1), ("RF_WHEEL_JNT", 2, 4),
        ("RH_WHEEL_JNT", 3, 2)]
    lf = h.motors[0]
    assert dict(lf.values) == {"kp": 20.0, "kd": 0.95, "ki": 0.0, "ilimit": 0.0,
                               "iratelimit": 0.0, "max_position_slip": 0.0,
                               "max_velocity_slip": 0.0, "enable_motor_temperature": 0.0,
                               "transmission": 9.0, "position_offset": 0.0}
    # continuous wheels: no position limit (0 = none); velocity and effort from the URDF
    assert (lf.limits.min_position, lf.limits.max_position, lf.limits.max_velocity,
            lf.limits.max_effort) == (0.0, 0.0, 30.0, 10.0)
    assert (lf.second_encoder_source, lf.second_encoder_transmission) == (-1, 0.0)
    assert {k: v for k, v in lf.resolutions.items() if v} == {
        "position_res": 64, "velocity_res": 64, "torque_res": 64, "q_current_res": 8,
        "temperature_res": 8}
    assert [(d.name, d.id, d.bus, dict(d.resolutions)) for d in h.distributors] == [
        ("dist_main", 32, 5, {"voltage": 64, "current": 64, "temperature": 64, "energy": 0,
                              "state": 0})]
    w = r.wheels
    assert w.drive == "mecanum"
    assert w.has_ik
    assert w.wheels == MECANUM_WHEELS
    assert w.joints == ("LF_WHEEL_JNT", "LH_WHEEL_JNT", "RF_WHEEL_JNT", "RH_WHEEL_JNT")
    assert w.radius == 0.05
    assert w.geometry == MecanumGeometry((0.235, 0.188), 135.0)
    assert w.twist_limits == TwistLimits(1.0, 0.8, 1.5)
    assert w.geometry_tolerance == 0.001
    assert r.joints == ()
    assert r.second_encoder_joints == ()
    assert r.distributors == ("dist_main",)
    assert r.postures == ()
    assert (w.mode, w.twist_filter) == ("ik", TwistFilter(True, 1.2))
    assert (r.command.input_frequency, r.command.best_effort_qos,
            r.command.deadline_misses_to_inactive) == (100.0, True, 10)
    assert (r.command.joints_reference_timeout, r.command.wheels_reference_timeout) == (0.5, 0.5)
    assert (r.publish.odometry, r.publish.performance) == (True, True)
    # the safety supervisor with omni_controller's defaults, on by default
    assert r.safety == Safety(True, 50.0, 57.0, 5.0, 24.0, 1.0, 5000, "damping", 3.0, 1.0,
                              "/nuc_heartbeat", {})
    # URDF facts: left wheels spin about +y, the mirrored right wheels about -y
    facts = r.facts.joints
    assert {j: facts[j].axis for j in w.joints} == {
        "LF_WHEEL_JNT": (0.0, 1.0, 0.0), "LH_WHEEL_JNT": (0.0, 1.0, 0.0),
        "RF_WHEEL_JNT": (0.0, -1.0, 0.0), "RH_WHEEL_JNT": (0.0, -1.0, 0.0)}
    assert facts["RH_WHEEL_JNT"].xyz == (-0.235, -0.188, -0.03)
    assert all(facts[j].type == "continuous" and not facts[j].bounded for j in w.joints)


def test_omniquad() -> None:
    r = model("omniquad")
    assert r.urdf.file == ROBOTS / "omniquad/urdf/omniquad.urdf.xacro"
    assert dict(r.urdf.args) == {"feet": "mecanum"}
    assert dict(r.urdf.packages) == {
        "mulinex_description": ROBOTS / "omniquad/urdf/mulinex_description"}
    assert (r.ros.distro, r.ros.controller_name, r.ros.messages_package) == (
        "jazzy", "omni_controller", "pi3hat_moteus_int_msgs")
    h = r.hardware
    assert (h.profile, h.interfaces, h.system_name, h.plugin) == (
        "pi3hat", "pi3hat", "Pi3Hat", "pi3hat_hw_interface/MoteusPi3Hat_Interface")
    assert h.parameters == (("timeout_ns", "0"), ("min_tx_wait_ns", "20000"),
                            ("rx_baseline_wait_ns", "200000"), ("rx_extra_wait_ns", "20000"),
                            ("CPU_affinity", "1"))
    by_joint = {m.joint: m for m in h.motors}
    wheel, kfe = by_joint["RF_WHEEL_JNT"], by_joint["LH_KFE"]
    # the wheel's own entry overrides motor_defaults key by key (limits too)
    assert (wheel.id, wheel.bus, wheel.values["transmission"], wheel.values["kp"],
            wheel.values["kd"], wheel.limits.max_velocity, wheel.limits.max_effort) == (
        10, 4, 15.0, 5.0, 0.025, 30.0, 5.0)
    assert (kfe.id, kfe.bus, kfe.values["transmission"], kfe.values["position_offset"],
            kfe.limits.min_position, kfe.limits.max_position, kfe.limits.max_velocity,
            kfe.limits.max_effort) == (6, 1, 9.0, -0.1059179, -2.6, 2.6, 10.0, 15.0)
    assert (kfe.second_encoder_source, kfe.second_encoder_transmission) == (1, 3.23076923)
    assert (kfe.resolutions["second_encoder_position_res"],
            kfe.resolutions["second_encoder_velocity_res"]) == (64, 64)
    assert by_joint["LH_HFE"].second_encoder_source == -1
    assert by_joint["LH_HFE"].resolutions["second_encoder_position_res"] == 0
    assert [(d.name, d.id, d.bus) for d in h.distributors] == [
        ("dist_front", 32, 5), ("dist_rear", 33, 5)]
    w = r.wheels
    assert w.drive == "mecanum"
    assert w.wheels == MECANUM_WHEELS
    assert w.radius is None  # from the URDF
    assert w.geometry == MecanumGeometry(None, 135.0)
    assert w.twist_limits == TwistLimits(0.5, 0.5, 1.0)
    assert r.joints == ("LF_HFE", "LF_KFE", "LH_HFE", "LH_KFE",
                        "RF_HFE", "RF_KFE", "RH_HFE", "RH_KFE")
    assert r.second_encoder_joints == ("LF_KFE", "LH_KFE", "RF_KFE", "RH_KFE")
    assert r.distributors == ("dist_front", "dist_rear")
    assert [p.name for p in r.postures] == ["rest", "stand", "homing"]
    rest, stand, homing = r.postures
    assert rest == Posture("rest", "rest_srv", (Segment(5.0, {j: 0.0 for j in r.joints}),),
                           0.0, 1.0, "cosine", False)
    qf = {"LF_HFE": 0.5, "LF_KFE": -1.1, "LH_HFE": -0.5, "LH_KFE": 1.1,
          "RF_HFE": 0.5, "RF_KFE": -1.1, "RH_HFE": -0.5, "RH_KFE": 1.1}
    assert stand.segments == (Segment(5.0, qf),)
    assert stand.end_kp_scale == 1.0
    qm = {"LF_HFE": 0.3, "LF_KFE": -0.6, "LH_HFE": -0.3, "LH_KFE": 0.6,
          "RF_HFE": 0.3, "RF_KFE": -0.6, "RH_HFE": -0.3, "RH_KFE": 0.6}
    assert homing == Posture("homing", "homing_srv", (Segment(2.0, qm), Segment(3.0, qf)),
                             1.0, 1.0, "quintic", True)
    # the fixed wheel geometry is taken at the first posture that ends stiff: stand
    assert r.nominal_posture == qf
    # default_config defaults to the rest posture's targets
    assert dict(r.safety.default_config) == {j: 0.0 for j in r.joints}
    assert (r.command.input_frequency, r.command.best_effort_qos,
            r.command.deadline_misses_to_inactive) == (100.0, True, 10)
    assert (r.publish.odometry, r.publish.pose, r.publish.performance) == (True, True, True)
    assert r.odometry == Odometry()  # the defaults: position deltas, 0.05 rad/s, odom, /tf
    facts = r.facts.joints
    lf_hfe = facts["LF_HFE"].limits
    assert lf_hfe is not None
    assert [lf_hfe.lower, lf_hfe.upper, lf_hfe.effort, lf_hfe.velocity] == [-2.1, 2.1, 20.0, 20.0]
    kfe = facts["RH_KFE"].limits
    assert kfe is not None and [kfe.lower, kfe.upper] == [-2.6, 2.6]
    # the real Mulinex mirrors the other way round: left wheels about -y
    assert {j: facts[j].axis for j in w.joints} == {
        "LF_WHEEL_JNT": (0.0, -1.0, 0.0), "LH_WHEEL_JNT": (0.0, -1.0, 0.0),
        "RF_WHEEL_JNT": (0.0, 1.0, 0.0), "RH_WHEEL_JNT": (0.0, 1.0, 0.0)}
    assert facts["LF_WHEEL_JNT"].parent == "LF_LOWER_LEG"
    assert [m.name for m in r.motors if m.second_encoder] == list(r.second_encoder_joints)


def test_quadruped() -> None:
    r = model("quadruped")
    assert r.wheels.drive == "none"
    assert not r.wheels.has_ik
    assert r.wheels.wheels == ()
    assert r.joints == tuple(f"{leg}_{j}" for leg in LEGS for j in ("HAA", "HFE", "KFE"))
    assert r.second_encoder_joints == ("LF_KFE", "LH_KFE", "RF_KFE", "RH_KFE")
    assert r.distributors == ("dist_left", "dist_right")
    qf = {"HAA": 0.0, "HFE": 0.6, "KFE": -1.2}
    sign = {"LF": 1, "LH": -1, "RF": 1, "RH": -1}
    targets = {f"{leg}_{j}": sign[leg] * qf[j] + 0.0 for leg in LEGS for j in qf}
    assert r.postures == (Posture("homing", "homing_srv", (Segment(3.0, targets),), 1.0, 1.0,
                                  "quintic", False),)
    # HAA is not listed under default_config: it takes 0 (there is no rest posture)
    assert (r.safety.critical_strategy, dict(r.safety.default_config)) == (
        "default_config", targets)
    assert (r.ros.distro, r.ros.controller_name) == ("jazzy", "omni_controller")
    assert (r.hardware.profile, r.hardware.system_name) == ("pi3hat", "Pi3Hat")
    assert [(m.joint, m.id, m.bus) for m in r.hardware.motors][:3] == [
        ("LF_HAA", 1, 3), ("LF_HFE", 2, 3), ("LF_KFE", 3, 3)]
    assert sorted(m.id for m in r.hardware.motors) == list(range(1, 13))
    assert (r.publish.odometry, r.publish.performance) == (False, True)
    haa = r.facts.joints["RH_HAA"]
    assert haa.axis == (1.0, 0.0, 0.0)
    assert haa.limits is not None and (haa.limits.lower, haa.limits.upper) == (-0.8, 0.8)
    assert haa.xyz == (-0.235, -0.15, 0.0)
    assert r.facts.joints["LF_FOOT_JNT"].type == "fixed"


def test_skidsteer() -> None:
    r = model("skidsteer")
    assert (r.ros.distro, r.ros.controller_name, r.ros.update_rate) == (
        "humble", "skid_controller", 500)
    h = r.hardware
    assert (h.profile, h.interfaces, h.sim, h.sim_kp, h.sim_kd) == (
        "gazebo", "sim", True, 40.0, 0.8)
    # Humble: ign_ros2_control (gz_ros2_control's humble branch)
    assert h.plugin == "ign_ros2_control/IgnitionSystem"
    assert h.gazebo is not None and (h.gazebo.filename, h.gazebo.name) == (
        "ign_ros2_control-system", "ign_ros2_control::IgnitionROS2ControlPlugin")
    # the sim interface set claims no temperature or current: those resolutions are 0
    assert {k: v for k, v in h.motors[0].resolutions.items() if v} == {
        "position_res": 64, "velocity_res": 64, "torque_res": 64}
    w = r.wheels
    assert w.drive == "differential"
    assert w.wheels == (
        Wheel("LEFT", "left_front_wheel_joint", True),
        Wheel("LEFT", "left_rear_wheel_joint", True),
        Wheel("RIGHT", "right_front_wheel_joint", False),
        Wheel("RIGHT", "right_rear_wheel_joint", False),
    )
    assert w.radius is None
    assert w.geometry == DifferentialGeometry(None)
    assert w.twist_limits == TwistLimits(1.2, 0.5, 2.0)  # y from the default
    assert r.joints == ()
    assert r.distributors == ()
    assert r.second_encoder_joints == ()
    assert (r.publish.odometry, r.publish.performance) == (True, False)
    assert not r.safety.enabled
    facts = r.facts.joints
    assert all(facts[j].axis == (0.0, 1.0, 0.0) for j in w.joints)
    assert facts["right_rear_wheel_joint"].xyz == (-0.235, -0.175, -0.04)


@pytest.mark.parametrize("name", EXAMPLES)
def test_the_motor_table_of_the_checks_gives_the_model_made_without_it(name: str) -> None:
    from generator.model.robot import build, hardware_motors
    from generator.source import schema
    from generator.source.load import load_yaml
    from generator.validate import hardware_checks

    robot = model(name)
    doc, _ = load_yaml(robot.source)
    data = schema.with_defaults(doc.data)
    found, table = hardware_checks.checked(doc, data, robot.facts)
    assert not [d for d in found if d.is_error]
    fresh = build(data, doc, robot.facts, robot.source)
    assert build(data, doc, robot.facts, robot.source, table) == fresh == robot
    if table is not None:  # the profile's checks read the table: it is the model's
        assert table[0] == hardware_motors(data)
        assert build(data, doc, robot.facts, robot.source, table).hardware.motors \
            is table[1].motors
        other = (table[0][:-1], table[1])  # of other motors: not taken
        assert build(data, doc, robot.facts, robot.source, other) == fresh


def test_some_example_makes_its_motor_table_in_the_checks() -> None:
    from generator.source import schema
    from generator.source.load import load_yaml
    from generator.validate import hardware_checks

    made = []
    for name in EXAMPLES:
        robot = model(name)
        doc, _ = load_yaml(robot.source)
        made.append(hardware_checks.checked(doc, schema.with_defaults(doc.data),
                                            robot.facts)[1] is not None)
    assert any(made)
