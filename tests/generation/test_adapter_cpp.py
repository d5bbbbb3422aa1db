"""The generated ros2_control adapter (src/<pkg>.cpp with its header and ros2_compat.hpp)
compiles warning-free (-std=c++17 -Wall -Wextra -Wpedantic -Werror) against the minimal ROS 2
API of tests/cpp/ros_api/, for both distro branches of ros2_compat.hpp (Humble: get_value /
void set_value; Jazzy: get_optional / bool set_value), for every example robot and for small
synthetic robots built here from the examples with edits, covering feature combinations the
examples miss. Each adapter is also linked with tests/cpp/adapter_smoke/smoke.cpp and run,
sanitized, through init, configure, activate, 500 update() cycles and deactivate. The
synthetic robots' core GoogleTests are also built and run.

All compiles run up front, two at a time (the machines have 2 cores).
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest
import yaml
from adapter_support import (
    DISTROS,
    FLAGS,
    ROS_API,
    Compiled,
    compile_adapter,
    messages_package,
    run_adapter,
    run_chained,
    run_odometry,
)
from generation_support import (
    GENERATED,
    ROBOT_NAMES,
    ROBOTS,
    build_and_run_core_tests,
    class_name,
    generate_package,
    package_dir,
)

from generator.model.features import features
from generator.pipeline import describe

pytestmark = pytest.mark.cpp

WORKERS = 2


def _sim_legs(d: dict[str, Any]) -> None:
    """Legs on the gazebo profile: velocity wheels, PD-effort joints, posture kinematics."""
    hw = d["hardware"]
    d["hardware"] = {"profile": "gazebo", "sim_gains": {"kp": 40.0, "kd": 0.8},
                     "motor_defaults": hw["motor_defaults"], "motors": hw["motors"]}
    d.pop("second_encoder_joints", None)
    d.pop("distributors", None)
    d["safety"] = {"enabled": False}


def _no_safety_postures(d: dict[str, Any]) -> None:
    d["safety"] = {"enabled": False}


def _differential_motors(d: dict[str, Any]) -> None:
    """A differential base on real hardware: a motor table, the pi3hat interface set."""
    hw = d["hardware"]
    d["hardware"] = {"profile": "pi3hat", "system_name": "Pi3Hat",
                     "motor_defaults": hw["motor_defaults"], "motors": hw["motors"]}


def _mecanum_quiet(d: dict[str, Any]) -> None:
    """No optional publisher: no odometry, performance or distributors."""
    d["publish"] = {"odometry": False, "performance": False}
    d["hardware"].pop("distributors", None)
    d.pop("distributors", None)


def _omni_motors(d: dict[str, Any]) -> None:
    """An omni base on real hardware, its safety supervisor on, filtered twist."""
    _differential_motors(d)
    d["safety"] = {"enabled": True}
    d["wheels"]["twist_filter"] = {"enabled": True, "cutoff_frequency": 2.0}


def _stamped_nav(d: dict[str, Any]) -> None:
    """What nav2 on Jazzy expects: a TwistStamped command, the pose at 20 Hz under a fixed
    frame prefix, no transform (robot_localization publishes it)."""
    d.setdefault("command", {})["twist_stamped"] = True
    d["publish"] = {"odometry": "pose", "performance": False}
    d["odometry"] = {"source": "velocity", "publish_rate": 20.0, "tf_frame_prefix": "robot1",
                     "enable_odom_tf": False, "base_frame_id": "base_footprint"}


def _direct_wheels(d: dict[str, Any]) -> None:
    """The wheels start in the direct mode (~/direct_wheels_cmd), not the IK mode: the
    generated tests of the twist path must switch to the IK mode, not assume it."""
    d["wheels"]["mode"] = "direct"


def _chained_legs(d: dict[str, Any]) -> None:
    """Wheels on legs, chainable: joint position references beside the twist's; no safety
    supervisor (no heartbeat in the driver)."""
    d["safety"] = {"enabled": False}
    d.setdefault("command", {})["chainable"] = True


def _chained_differential(d: dict[str, Any]) -> None:
    """A differential base, chainable: no linear/y/velocity reference."""
    d.setdefault("command", {})["chainable"] = True


SYNTHETIC: dict[str, tuple[str, Callable[[dict[str, Any]], None]]] = {
    "sim_legs": ("omniquad", _sim_legs),
    "no_safety_postures": ("quadruped", _no_safety_postures),
    "differential_motors": ("skidsteer", _differential_motors),
    "mecanum_quiet": ("omnicar", _mecanum_quiet),
    "omni_motors": ("kiwi", _omni_motors),
    "stamped_nav": ("omnicar", _stamped_nav),
    "direct_mecanum": ("omnicar", _direct_wheels),
    "direct_differential": ("skidsteer", _direct_wheels),
    "chained_legs": ("omniquad", _chained_legs),
    "chained_differential": ("skidsteer", _chained_differential),
}


def synthetic_robot(name: str, root: Path) -> Path:
    """robots/<base> copied to root/<name>, its robot.yaml renamed and edited."""
    base, edit = SYNTHETIC[name]
    robot_dir = root / name
    shutil.copytree(ROBOTS / base, robot_dir)
    description = robot_dir / "robot.yaml"
    data = yaml.safe_load(description.read_text(encoding="utf-8"))
    data["name"] = name
    edit(data)
    description.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return robot_dir


@pytest.fixture(scope="session")
def synthetic_packages(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("synthetic")
    return {name: generate_package(synthetic_robot(name, root / "robots"), name, root / name)
            for name in SYNTHETIC}


@pytest.fixture(scope="session")
def adapter_builds(synthetic_packages: dict[str, Path],
                   tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str], Compiled]:
    """(robot, distro) -> the compile of its adapter, for the examples and the synthetics."""
    root = tmp_path_factory.mktemp("adapters")
    packages = _packages(synthetic_packages)
    jobs = [(robot, distro) for robot in packages for distro in DISTROS]

    def run(job: tuple[str, str]) -> Compiled:
        robot, distro = job
        package = packages[robot]
        work = root / f"{robot}-{distro}"
        work.mkdir()
        return compile_adapter(package, _messages(package), distro, work)

    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        return dict(zip(jobs, pool.map(run, jobs), strict=True))


def _packages(synthetic: dict[str, Path]) -> dict[str, Path]:
    return {robot: package_dir(robot) for robot in ROBOT_NAMES} | synthetic


def _messages(package: Path) -> Path:
    return package.parents[1] / messages_package(package)


@pytest.fixture(scope="session")
def adapter_runs(synthetic_packages: dict[str, Path],
                 tmp_path_factory: pytest.TempPathFactory) -> dict[str, Compiled]:
    """robot -> its adapter built with the smoke driver and run (sanitized)."""
    root = tmp_path_factory.mktemp("adapter_runs")
    packages = _packages(synthetic_packages)

    def run(robot: str) -> Compiled:
        work = root / robot
        work.mkdir()
        return run_adapter(packages[robot], _messages(packages[robot]), class_name(robot), work)

    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        return dict(zip(packages, pool.map(run, packages), strict=True))


def expected_claims(robot_dir: Path) -> tuple[list[str], list[str]]:
    """(commands, states) the controller of a description must claim, from its features, by
    the rules of generator/model/interface_use.py restated here: a wheel's effort command
    never (the pi3hat plugin sends its initial 0); package loss and the Pi3Hat system states
    with ~/performance; distributor current and temperature with ~/distributors_state, the
    voltage also for the safety supervisor; second encoders where declared; temperatures and
    currents always (~/joints_state carries them)."""
    described = describe(robot_dir)
    assert described.robot is not None
    r = described.robot
    f = features(r)
    commands: list[str] = []
    states: list[str] = []
    if f.sim:
        for m in r.motors:
            commands.append(f"{m.name}/" + ("velocity" if m.role == "wheel" else "effort"))
        for m in r.motors:
            states += [f"{m.name}/{s}" for s in ("position", "velocity", "effort")]
        return commands, states
    for m in r.motors:
        wheel = m.role == "wheel"
        commands += [f"{m.name}/{c}" for c in ("position", "velocity", "effort",
                                                "kp_scale_value", "kd_scale_value")
                     if not (wheel and c == "effort")]
    for m in r.motors:
        states += [f"{m.name}/{s}" for s in ("position", "velocity", "effort", "temperature",
                                               "q_current")]
        states += [f"{m.name}/package_loss"] if f.performance else []
    states += [f"{m.name}_second_encoder/{s}" for m in r.motors if m.second_encoder
               for s in ("position", "velocity")]
    for d in r.distributors:
        states += [f"{d}/voltage"] if f.distributor_states or f.safety else []
        states += [f"{d}/{s}" for s in ("current", "temperature") if f.distributor_states]
    states += [f"Pi3Hat/{s}" for s in ("validity_loss", "cycle_duration") if f.performance]
    return commands, states


@pytest.mark.parametrize("robot", [*ROBOT_NAMES, *SYNTHETIC])
def test_the_adapter_claims_what_its_features_use(
        robot: str, adapter_runs: dict[str, Compiled], tmp_path: Path) -> None:
    ran = adapter_runs[robot]
    assert ran.ok, ran.log[-4000:]
    robot_dir = ROBOTS / robot if robot in ROBOT_NAMES else synthetic_robot(robot, tmp_path)
    commands, states = expected_claims(robot_dir)
    lines = ran.log.splitlines()
    assert [x.removeprefix("claimed command ") for x in lines
            if x.startswith("claimed command ")] == commands
    assert [x.removeprefix("claimed state ") for x in lines
            if x.startswith("claimed state ")] == states


@pytest.mark.parametrize("robot", [*ROBOT_NAMES, *SYNTHETIC])
def test_adapter_runs_the_controller_manager_sequence(
        robot: str, adapter_runs: dict[str, Compiled]) -> None:
    ran = adapter_runs[robot]
    assert ran.ok, f"the {robot} adapter failed its smoke run:\n{ran.log[-8000:]}"
    assert "500 cycles" in ran.log


@pytest.mark.parametrize("distro", sorted(DISTROS))
@pytest.mark.parametrize("robot", [*ROBOT_NAMES, *SYNTHETIC])
def test_adapter_compiles(robot: str, distro: str,
                          adapter_builds: dict[tuple[str, str], Compiled]) -> None:
    built = adapter_builds[(robot, distro)]
    assert built.ok, f"the {robot} adapter does not compile for {distro}:\n{built.log[-8000:]}"


def _pose_odometry(package: Path) -> bool:
    return (package / "include" / package.name / "core" / "odometry.hpp").is_file()


# The examples that publish nav_msgs/Odometry (publish.odometry: pose).
POSE_ODOMETRY = [r for r in ROBOT_NAMES if _pose_odometry(package_dir(r))]


@pytest.fixture(scope="session")
def odometry_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str], Compiled]:
    """(robot, distro) -> tests/cpp/adapter_smoke/odometry.cpp run against its adapter."""
    root = tmp_path_factory.mktemp("odometry_runs")

    def run(job: tuple[str, str]) -> Compiled:
        robot, distro = job
        package = package_dir(robot)
        params = yaml.safe_load((package / "src" / f"{package.name}_parameters.yaml")
                                .read_text(encoding="utf-8"))
        (root_params,) = params.values()
        work = root / f"{robot}-{distro}"
        work.mkdir()
        posture = (package / "include" / package.name / "core" / "posture_kinematics.hpp")
        return run_odometry(package, _messages(package), class_name(robot),
                            root_params["base_frame_id"]["default_value"], posture.is_file(),
                            distro, work)

    jobs = [(robot, distro) for robot in POSE_ODOMETRY for distro in DISTROS]
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        return dict(zip(jobs, pool.map(run, jobs), strict=True))


def test_the_wheeled_examples_publish_pose_odometry() -> None:
    assert POSE_ODOMETRY == ["kiwi", "omnicar", "omniquad"]  # mecanum, J(q), omni


@pytest.mark.parametrize("distro", sorted(DISTROS))
@pytest.mark.parametrize("robot", POSE_ODOMETRY)
def test_odometry_frames_pose_and_services(robot: str, distro: str,
                                           odometry_runs: dict[tuple[str, str], Compiled]) -> None:
    """~/odom and /tf name the same frames under no namespace, one and two levels of it
    (tf_frame_prefix "~"), come at odom_publish_rate, carry the closed-form pose of the driven
    arc and the covariances in the 6 x 6 layout; ~/reset_odometry and, on Jazzy only,
    ~/set_odometry apply."""
    ran = odometry_runs[(robot, distro)]
    assert ran.ok, f"the {robot} odometry run failed for {distro}:\n{ran.log[-8000:]}"
    assert ran.log.count("/tf robot1/odom -> robot1/base_link") == 1, ran.log[-3000:]
    # odom_publish_rate 50 Hz at 500 Hz for 500 cycles: the first cycle, then every tenth
    assert ran.log.count("~/odom published 51 times, /tf 51 times in 500 cycles") == 3
    assert ran.log.count("/tf fleet/robot2/odom -> fleet/robot2/base_link") == 1
    applied = "~/reset_odometry and ~/set_odometry applied"
    assert ran.log.count(applied) == (3 if distro == "jazzy" else 0), ran.log[-3000:]
    assert ran.log.count("no control_msgs/SetOdometry") == (3 if distro == "humble" else 0)


def _chainable(package: Path) -> bool:
    return (package / "include" / package.name / "core" / "chaining.hpp").is_file()


# The examples with command.chainable.
CHAINABLE = [r for r in ROBOT_NAMES if _chainable(package_dir(r))]
CHAINED_SYNTHETIC = ["chained_legs", "chained_differential"]
# Humble, Jazzy (4.33) and a Jazzy from 4.44 on (on_export_reference_interfaces deprecated).
CHAINED_DISTROS = [*sorted(DISTROS), "jazzy_latest"]


@pytest.fixture(scope="session")
def chained_runs(synthetic_packages: dict[str, Path],
                 tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str], Compiled]:
    """(robot, distro) -> tests/cpp/adapter_smoke/chained.cpp run against its adapter."""
    root = tmp_path_factory.mktemp("chained_runs")
    packages = _packages(synthetic_packages)

    def run(job: tuple[str, str]) -> Compiled:
        robot, distro = job
        work = root / f"{robot}-{distro}"
        work.mkdir()
        return run_chained(packages[robot], _messages(packages[robot]), class_name(robot),
                           distro, work)

    jobs = [(r, d) for r in [*CHAINABLE, *CHAINED_SYNTHETIC] for d in CHAINED_DISTROS]
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        return dict(zip(jobs, pool.map(run, jobs), strict=True))


def test_the_chainable_examples() -> None:
    assert CHAINABLE == ["omnicar"]  # imported configs and the other examples: plain controllers


@pytest.mark.parametrize("distro", CHAINED_DISTROS)
@pytest.mark.parametrize("robot", [*CHAINABLE, *CHAINED_SYNTHETIC])
def test_chained_mode_reads_the_references_not_the_topic(
        robot: str, distro: str, chained_runs: dict[tuple[str, str], Compiled]) -> None:
    """Chained: 100 twists on ~/twist_cmd leave every wheel command at exactly 0, the same twist
    written through the exported reference interfaces turns the wheels the IK's way (and a
    joint's position reference is its position command), each value consumed. Not chained:
    ~/twist_cmd drives, the reference values are never read."""
    ran = chained_runs[(robot, distro)]
    assert ran.ok, f"the {robot} chained run failed for {distro}:\n{ran.log[-8000:]}"
    for line in ("(chained): after 100 twists on ~/twist_cmd the wheels stand",
                 "(chained): after 100 references the wheels follow the IK, the values consumed",
                 "(topic): after 100 twists on ~/twist_cmd the wheels turn",
                 "(topic): after 100 references the wheels follow the IK, the values kept"):
        assert ran.log.count(line) == 1, (line, ran.log[-3000:])


def test_the_examples_messages_package_is_the_golden_one() -> None:
    for robot in ROBOT_NAMES:
        assert (GENERATED / messages_package(package_dir(robot)) / "msg").is_dir(), robot


@pytest.mark.parametrize("name", sorted(SYNTHETIC))
def test_synthetic_robot_core_tests_pass(name: str, synthetic_packages: dict[str, Path],
                                         tmp_path: Path) -> None:
    listed = build_and_run_core_tests(synthetic_packages[name], tmp_path)
    assert listed.count("\n  ") >= 10, listed
    if name.startswith("direct_"):  # they ran in a core that starts in the direct mode
        params = synthetic_packages[name] / "include" / f"{name}_controller" / "core" / "params.hpp"
        assert "  bool wheel_mode_direct = true;\n" in params.read_text(encoding="utf-8")
        assert "StartsInTheDeclaredModeAndFollowsItsInput" in listed
        assert "EveryStateAndEvent" in listed


# The minimal API must reject what the real one rejects, or the distro matrix proves nothing.
API_MISUSE = {
    "jazzy_get_value_is_deprecated": (
        "jazzy", "double f(const hardware_interface::LoanedStateInterface & i) "
        "{ return i.get_value(); }", "-Werror=deprecated-declarations"),
    "jazzy_set_value_result_must_be_used": (
        "jazzy", "void f(hardware_interface::LoanedCommandInterface & i) { i.set_value(1.0); }",
        "-Werror=unused-result"),
    "humble_has_no_get_optional": (
        "humble", "bool f(const hardware_interface::LoanedStateInterface & i) "
        "{ return i.get_optional<double>().has_value(); }", "get_optional"),
    "humble_has_no_set_odometry": (  # control_msgs 4.x: SetOdometry came with 5.8 (Jazzy)
        "humble", '#include "control_msgs/srv/set_odometry.hpp"', "set_odometry.hpp"),
    "jazzy_reference_interface_on_a_double_is_deprecated": (  # hardware_interface >= 4.18
        "jazzy", "double v = 0.0; hardware_interface::CommandInterface i(\"c\", \"x\", &v);",
        "-Werror=deprecated-declarations"),
    "humble_update_reference_from_subscribers_takes_no_arguments": (
        "humble", '#include "controller_interface/chainable_controller_interface.hpp"\n'
        "struct C : controller_interface::ChainableControllerInterface { "
        "controller_interface::return_type update_reference_from_subscribers("
        "const rclcpp::Time &, const rclcpp::Duration &) override; };", "override"),
    "jazzy_update_reference_from_subscribers_takes_the_time": (
        "jazzy", '#include "controller_interface/chainable_controller_interface.hpp"\n'
        "struct C : controller_interface::ChainableControllerInterface { "
        "controller_interface::return_type update_reference_from_subscribers() override; };",
        "override"),
    "chainable_update_is_final": (
        "humble", '#include "controller_interface/chainable_controller_interface.hpp"\n'
        "struct C : controller_interface::ChainableControllerInterface { "
        "controller_interface::return_type update(const rclcpp::Time &, "
        "const rclcpp::Duration &) override; };", "final"),
    "log_arguments_are_format_checked": (
        "humble", 'void f() { RCLCPP_INFO(rclcpp::Logger(), "%zu", 1.0); }',
        "-Werror=format="),
}


@pytest.mark.parametrize("case", sorted(API_MISUSE))
def test_the_minimal_api_rejects_misuse(case: str, tmp_path: Path) -> None:
    distro, body, error = API_MISUSE[case]
    compiler = shutil.which("g++")
    if compiler is None:
        pytest.skip("no C++ compiler")
    source = tmp_path / "misuse.cpp"
    source.write_text('#include "hardware_interface/loaned_command_interface.hpp"\n'
                      '#include "hardware_interface/loaned_state_interface.hpp"\n'
                      '#include "rclcpp/rclcpp.hpp"\n' + body + "\n", encoding="utf-8")
    done = subprocess.run([compiler, *FLAGS, *DISTROS[distro], f"-I{ROS_API}", "-c",
                           str(source), "-o", str(tmp_path / "misuse.o")],
                          capture_output=True, text=True, check=False)
    assert done.returncode != 0
    assert error in done.stderr, done.stderr
