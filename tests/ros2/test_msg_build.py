"""Build interface packages with the genuine CMake + ament_cmake + rosidl pipeline."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from ros2build import (
    FIXTURE_MSG_PACKAGE,
    MSG_PACKAGE_DIRS,
    MSG_PACKAGE_IDS,
    TIMINGS,
    BuildResult,
    build_msg_package,
    build_package,
    prefix_env,
    ros2env,
    run_step,
)

pytestmark = pytest.mark.ros2


def snake(name: str) -> str:
    """rosidl's file name for a message type: JointsCommand -> joints_command."""
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def squash(text: str) -> str:
    """Whitespace collapsed: CMake re-wraps the messages it relays."""
    return " ".join(text.split())


def msg_names(src_dir: Path) -> list[str]:
    return sorted(p.stem for p in (src_dir / "msg").glob("*.msg"))


# --------------------------------------------------------------------------
# The environment itself


def test_ament_prefix_is_the_venv_root(ros2_venv: Path) -> None:
    assert ros2env.ament_prefix(ros2_venv) == ros2_venv
    index = ros2_venv / "share/ament_index/resource_index/packages"
    for package in ("ament_cmake_core", "rosidl_default_generators", "std_msgs", "rclpy"):
        assert (index / package).is_file(), package
    assert (ros2_venv / "share/std_msgs/cmake/std_msgsConfig.cmake").is_file()
    assert ros2env.vendored_lib_dirs(ros2_venv), "no site-packages/ros_*.libs folders"


def test_build_machine_paths_are_fixed(ros2_venv: Path) -> None:
    exports = sorted(ros2_venv.glob("share/*/cmake/export_*__rosidl_generator_pyExport.cmake"))
    assert len(exports) >= 12
    for path in exports:
        text = path.read_text()
        assert "/opt/python" not in text, path
        includes = re.search(r'INTERFACE_INCLUDE_DIRECTORIES "([^"]*)"', text)
        assert includes is not None, path
        for folder in includes.group(1).split(";"):
            assert Path(folder).is_dir(), f"{path}: {folder}"
    assert (ros2_venv / ros2env.PATHFIX_MARKER).is_file()
    assert ros2env.fix_paths(ros2_venv) == [], "the fix-up is not idempotent"


def test_environment_variables(ros2_venv: Path) -> None:
    env = ros2env.environment(ros2_venv, domain_id=42, base={"PATH": "/usr/bin"})
    assert env["AMENT_PREFIX_PATH"] == str(ros2_venv)
    assert env["CMAKE_PREFIX_PATH"] == str(ros2_venv)
    assert env["RMW_IMPLEMENTATION"] == "rmw_fastrtps_cpp"
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert env["ROS_DOMAIN_ID"] == "42"
    assert env["PATH"].split(":") == [str(ros2_venv / "bin"), "/usr/bin"]
    libs = env["LD_LIBRARY_PATH"].split(":")
    assert libs[0] == str(ros2_venv / "lib")
    assert {str(p) for p in ros2env.vendored_lib_dirs(ros2_venv)} <= set(libs)
    sourced = ros2env.environment(ros2_venv, base={"AMENT_PREFIX_PATH": "/opt/ros/jazzy"})
    assert sourced["AMENT_PREFIX_PATH"] == str(ros2_venv), "a sourced ROS leaked in"
    assert sourced["ROS_DOMAIN_ID"] == "0"

    with_prefix = ros2env.add_prefix(env, Path("/x/install"))
    assert with_prefix["AMENT_PREFIX_PATH"] == f"/x/install:{ros2_venv}"
    assert with_prefix["LD_LIBRARY_PATH"].startswith("/x/install/lib:")
    py = "/x/install/lib/python3.11/site-packages"
    assert with_prefix["PYTHONPATH"].split(":")[0] == py
    assert env == ros2env.environment(ros2_venv, domain_id=42, base={"PATH": "/usr/bin"})


def test_lock_covers_the_requirements() -> None:
    lock = {pin.split("==")[0]: pin for pin in ros2env.LOCK}
    assert len(lock) == len(ros2env.LOCK), "duplicate names in the lock"
    for requirement in ros2env.REQUIREMENTS:
        name = requirement.split("==")[0]
        assert lock.get(name) == requirement, requirement
    for pin, sha in ros2env.LOCK.items():
        assert re.fullmatch(r"[a-z0-9-]+==[0-9][0-9a-z.]*", pin), pin
        assert re.fullmatch(r"[0-9a-f]{64}", sha), pin
    assert ros2env.requirements_text().count("--hash=sha256:") == len(ros2env.LOCK)
    assert ros2env.lock_key() == ros2env.lock_key()


def test_cli_env_prints_exports(ros2_venv: Path) -> None:
    step = run_step(
        "ros2env env",
        [str(ros2env.python_exe(ros2_venv)), str(ros2env.__file__), "env", "--domain-id", "7"],
        {**ros2env.environment(ros2_venv), "_ROS_WHEELS_BOOTSTRAP_COMPLETE": "1"},
        timeout=120,
    )
    assert step.ok, step.describe()
    lines = step.output.strip().splitlines()
    assert "export ROS_DOMAIN_ID=7" in lines
    assert f"export AMENT_PREFIX_PATH={ros2_venv}" in lines
    assert all(line.startswith("export ") for line in lines)


def test_failed_install_reports_pip_output(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(ros2env, "LOCK", {"ros-jazzy-rclpy==0.0.0": "0" * 64})
    monkeypatch.setattr(ros2env, "PIP_FORMAT_ARGS", ("--no-index",))
    venv = tmp_path / "broken-venv"
    with pytest.raises(ros2env.Ros2EnvError) as info:
        ros2env.ensure(venv, quiet=True)
    message = str(info.value)
    assert "pip install" in message
    assert "ros-jazzy-rclpy==0.0.0" in message
    assert "No matching distribution" in message or "Could not find" in message
    assert not ros2env.is_ready(venv)


def test_refuses_to_replace_a_foreign_folder(tmp_path: Path) -> None:
    foreign = tmp_path / "not-ours"
    foreign.mkdir()
    (foreign / "precious.txt").write_text("keep me")
    with pytest.raises(ros2env.Ros2EnvError, match="not made by ros2env"):
        ros2env.ensure(foreign, quiet=True)
    assert (foreign / "precious.txt").read_text() == "keep me"


# --------------------------------------------------------------------------
# Building message packages


@pytest.mark.parametrize("src_dir", MSG_PACKAGE_DIRS, ids=MSG_PACKAGE_IDS)
def test_build_installs_the_interfaces(
    src_dir: Path, msg_build: Callable[[Path], BuildResult]
) -> None:
    result = msg_build(src_dir)
    failed = result.failed
    assert failed is None, failed.describe() if failed else ""
    prefix, pkg = result.install_prefix, src_dir.name
    assert (prefix / f"share/ament_index/resource_index/packages/{pkg}").is_file()
    assert (prefix / f"share/ament_index/resource_index/rosidl_interfaces/{pkg}").is_file()
    assert (prefix / f"share/{pkg}/cmake/{pkg}Config.cmake").is_file()
    for suffix in (
        "rosidl_generator_c",
        "rosidl_generator_py",
        "rosidl_typesupport_c",
        "rosidl_typesupport_cpp",
        "rosidl_typesupport_fastrtps_c",
        "rosidl_typesupport_fastrtps_cpp",
        "rosidl_typesupport_introspection_c",
        "rosidl_typesupport_introspection_cpp",
    ):
        assert (prefix / f"lib/lib{pkg}__{suffix}.so").is_file(), suffix
    python_pkg = prefix / "lib/python3.11/site-packages" / pkg
    for name in msg_names(src_dir):
        base = snake(name)
        assert (prefix / f"include/{pkg}/{pkg}/msg/{base}.hpp").is_file(), name
        assert (prefix / f"include/{pkg}/{pkg}/msg/{base}.h").is_file(), name
        assert (prefix / f"share/{pkg}/msg/{name}.msg").is_file(), name
        assert (prefix / f"share/{pkg}/msg/{name}.idl").is_file(), name
        assert (python_pkg / f"msg/_{base}.py").is_file(), name


@pytest.mark.parametrize("src_dir", MSG_PACKAGE_DIRS, ids=MSG_PACKAGE_IDS)
def test_generated_python_imports(
    src_dir: Path, ros2_venv: Path, msg_prefix: Callable[[Path], Path]
) -> None:
    prefix = msg_prefix(src_dir)
    names = msg_names(src_dir)
    script = (
        f"import {src_dir.name}.msg as m\n"
        f"for n in {names!r}:\n"
        "    t = getattr(m, n)\n"
        "    print(n, *t.get_fields_and_field_types())\n"
    )
    step = run_step(
        "import",
        [str(ros2env.python_exe(ros2_venv)), "-c", script],
        prefix_env(prefix, venv=ros2_venv),
        timeout=120,
    )
    assert step.ok, step.describe()
    printed = {line.split()[0] for line in step.output.splitlines() if line.strip()}
    assert printed == set(names)


@pytest.mark.parametrize("src_dir", MSG_PACKAGE_DIRS, ids=MSG_PACKAGE_IDS)
def test_build_msg_package_returns_the_prefix(
    src_dir: Path, ros2_venv: Path, msg_build: Callable[[Path], BuildResult]
) -> None:
    """The helper for generated packages; rebuilt in the session's build tree."""
    first = msg_build(src_dir)
    assert first.ok, first.failed.describe() if first.failed else ""
    work_dir = first.install_prefix.parent
    prefix = build_msg_package(src_dir, work_dir, venv=ros2_venv)
    assert prefix == first.install_prefix
    assert (prefix / f"include/{src_dir.name}").is_dir()


BROKEN_MSGS = {
    # field names must be lower case: rosidl_adapter rejects it while configuring
    "uppercase-field": (
        "float64[] Kp_scale",
        "configure",
        ["'Kp_scale' is an invalid field name"],
    ),
    # not a primitive and not a valid message name
    "invalid-type": (
        "float65[] kp_scale",
        "configure",
        ["'float65' is an invalid message name"],
    ),
    # a well-formed name of a message that does not exist: the build fails
    "unknown-type": (
        "MotorGains[] kp_scale",
        "build",
        ["rosidl_generator_type_description", "MotorGains"],
    ),
}


@pytest.mark.parametrize("case", sorted(BROKEN_MSGS))
def test_broken_msg_fails_with_rosidl_message(case: str, ros2_venv: Path, tmp_path: Path) -> None:
    field, failing_step, expected = BROKEN_MSGS[case]
    src = tmp_path / "src" / FIXTURE_MSG_PACKAGE.name
    shutil.copytree(FIXTURE_MSG_PACKAGE, src)
    msg = src / "msg/JointsCommand.msg"
    text = msg.read_text()
    assert "float64[] kp_scale" in text
    msg.write_text(text.replace("float64[] kp_scale", field))

    result = build_package(src, tmp_path / "work", venv=ros2_venv)
    TIMINGS[f"broken msg ({case}): until failure"] = sum(s.seconds for s in result.steps)
    assert not result.ok, "a broken .msg built successfully"
    failed = result.failed
    assert failed is not None and failed.name == failing_step, [
        (s.name, s.returncode) for s in result.steps
    ]
    for fragment in expected:
        assert fragment in squash(failed.output), failed.describe()

    with pytest.raises(AssertionError) as info:
        build_msg_package(src, tmp_path / "work", venv=ros2_venv)
    assert expected[0] in squash(str(info.value)), "the error must carry the build's own output"


_RACE_SCRIPT = r"""
import importlib.util, pathlib, sys, time
spec = importlib.util.spec_from_file_location("ros2env", sys.argv[1])
ros2env = importlib.util.module_from_spec(spec)
sys.modules["ros2env"] = ros2env
spec.loader.exec_module(ros2env)
venv, counter = pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])

def fake_install(venv, python, log, timeout):  # stands in for venv + pip
    with counter.open("a") as handle:
        handle.write("install\n")
    time.sleep(1.5)
    venv.mkdir(parents=True, exist_ok=True)
    (venv / ros2env.INSTALLING_MARKER).write_text("")

def fake_fix(venv):
    (venv / ros2env.PATHFIX_MARKER).write_text("")
    return []

ros2env._install, ros2env.fix_paths = fake_install, fake_fix
ros2env._smoke_test = lambda venv, log: None
print(ros2env.ensure(venv, quiet=True))
"""


def test_concurrent_ensure_installs_once(tmp_path: Path) -> None:
    """Two processes racing to create one venv: one installs, the other waits."""
    venv, counter = tmp_path / "ros2-race", tmp_path / "installs.txt"
    cmd = [sys.executable, "-c", _RACE_SCRIPT, str(ros2env.__file__), str(venv), str(counter)]
    procs = [
        subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    outputs = [p.communicate(timeout=60) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], outputs
    assert [out.strip() for out, _ in outputs] == [str(venv), str(venv)]
    assert counter.read_text().splitlines() == ["install"]
    assert ros2env.is_ready(venv)
    assert any("waiting for" in err for _, err in outputs), outputs
