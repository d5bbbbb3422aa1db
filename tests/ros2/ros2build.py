"""Build and check ROS 2 interface packages in the PyPI-wheel Jazzy environment.

Reusable by any test that has a package directory (the fixture package here,
or a package mulinex-gen generated into ``generated/<pkg>/``)::

    from ros2build import build_msg_package, parse_msg, validate_package_xml

    prefix = build_msg_package(src_dir, tmp_path)      # raises with the build log tail
    info = validate_package_xml(src_dir / "package.xml")
    spec = parse_msg(src_dir / "msg" / "JointsCommand.msg")

Everything ROS runs in the venv made by ``tools/ros2env.py`` (created on first
use, then reused from the cache), never in the interpreter running pytest.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shlex
import subprocess
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

HERE = Path(__file__).resolve().parent
REPO_ROOT = HERE.parents[1]
GENERATED = REPO_ROOT / "generated"
#: The message package mulinex-gen generates for the example robots (committed golden output).
FIXTURE_MSG_PACKAGE = GENERATED / "pi3hat_moteus_int_msgs"
CPP_TEST_DIR = HERE / "cpp"
RCLPY_LOOPBACK_SCRIPT = HERE / "rclpy_loopback.py"

#: The twelve joints of the omniquad: four wheels, then hip/knee of each leg.
OMNIQUAD_JOINTS: tuple[str, ...] = (
    "LF_WHEEL_JNT",
    "LH_WHEEL_JNT",
    "RF_WHEEL_JNT",
    "RH_WHEEL_JNT",
    "LF_HFE",
    "LF_KFE",
    "LH_HFE",
    "LH_KFE",
    "RF_HFE",
    "RF_KFE",
    "RH_HFE",
    "RH_KFE",
)

#: The robots' definitions (CentroEPiaggio/docker_nuc_mulinex, src/pi3hat_moteus_int_msgs),
#: fields only, typed here (the hash test and the field test compare against them).
PI3HAT_REFERENCE_MSGS: dict[str, str] = {
    "Counter": "std_msgs/Header header\nint32[] counter_try\nint32[] state_moviment\n"
               "int32[] phase_test\n",
    "DistributorsState": "std_msgs/Header header\nstring[] name\nfloat64[] current\n"
                         "float64[] voltage\nfloat64[] temperature\n",
    "JointsCommand": "std_msgs/Header header\nstring[] name\nfloat64[] position\n"
                     "float64[] velocity\nfloat64[] effort\nfloat64[] kp_scale\n"
                     "float64[] kd_scale\n",
    "JointsStates": "std_msgs/Header header\nstring[] name\nfloat64[] position\n"
                    "float64[] velocity\nfloat64[] effort\nfloat64[] current\n"
                    "float64[] temperature\nfloat64[] sec_enc_pos\nfloat64[] sec_enc_vel\n"
                    "float64[] voltage\nfloat64[] power\n",
    "OmniMulinexCommand": "std_msgs/Header header\nfloat64 v_x # in the base frame\n"
                          "float64 v_y\nfloat64 omega\nfloat64 height_rate\n",
    "PacketPass": "std_msgs/Header header\nfloat64 valid\nfloat64 cycle_dur\n"
                  "float64 write2read_dur\nstring[] name\nfloat64[] pack_loss\n",
}


MSG_PACKAGES_ENV_VAR = "MULINEX_ROS2_MSG_PACKAGES"


def msg_package_dirs() -> list[Path]:
    """Interface package folders the parametrised tests run on.

    Every message package mulinex-gen generated into generated/ (a folder whose package.xml
    is a member of rosidl_interface_packages), unless ``MULINEX_ROS2_MSG_PACKAGES`` lists
    folders (separated by ``:``).
    """
    configured = os.environ.get(MSG_PACKAGES_ENV_VAR, "")
    dirs = [Path(p).resolve() for p in configured.split(os.pathsep) if p.strip()]
    generated = sorted(
        p.parent for p in GENERATED.glob("*/package.xml")
        if "rosidl_interface_packages" in p.read_text(encoding="utf-8")
    )
    return dirs or generated


def package_id(path: Path) -> str:
    """Short test id of a package folder (relative to the repository when inside it)."""
    try:
        return str(path.resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(path)


MSG_PACKAGE_DIRS = msg_package_dirs()
MSG_PACKAGE_IDS = [package_id(p) for p in MSG_PACKAGE_DIRS]

#: Wall-clock seconds of the steps measured during a test session.
TIMINGS: dict[str, float] = {}


def _load_ros2env() -> ModuleType:
    name = "ros2env"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, REPO_ROOT / "tools" / "ros2env.py")
    if spec is None or spec.loader is None:
        raise ImportError("cannot load tools/ros2env.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


ros2env = _load_ros2env()


class Ros2BuildError(AssertionError):
    """A build step failed; the message carries the step's own output tail."""


def tail(text: str, lines: int = 60) -> str:
    """The last lines of text."""
    return "\n".join(text.rstrip().splitlines()[-lines:])


@dataclass
class Step:
    """One command of a build, with its merged stdout/stderr."""

    name: str
    cmd: list[str]
    returncode: int
    seconds: float
    output: str

    @property
    def ok(self) -> bool:
        return self.returncode == 0

    def describe(self, lines: int = 60) -> str:
        return (
            f"{self.name} failed (exit {self.returncode}, {self.seconds:.1f} s): "
            f"{shlex.join(self.cmd)}\n--- output (last {lines} lines) ---\n"
            f"{tail(self.output, lines)}"
        )


@dataclass
class BuildResult:
    """Outcome of :func:`build_package`."""

    src_dir: Path
    build_dir: Path
    install_prefix: Path
    steps: list[Step] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return bool(self.steps) and all(s.ok for s in self.steps)

    @property
    def failed(self) -> Step | None:
        return next((s for s in self.steps if not s.ok), None)

    @property
    def output(self) -> str:
        return "\n".join(s.output for s in self.steps)

    def seconds(self, name: str) -> float:
        return next(s.seconds for s in self.steps if s.name == name)


def run_step(
    name: str,
    cmd: Sequence[str],
    env: Mapping[str, str],
    *,
    cwd: Path | None = None,
    timeout: float = 600.0,
) -> Step:
    """Run cmd with env; never raises on failure (see :attr:`Step.ok`)."""
    started = time.monotonic()
    try:
        proc = subprocess.run(
            list(cmd),
            env=dict(env),
            cwd=cwd,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=timeout,
            check=False,
        )
        code, output = proc.returncode, proc.stdout
    except subprocess.TimeoutExpired as exc:
        raw = exc.stdout or b""
        output = raw.decode(errors="replace") if isinstance(raw, bytes) else raw
        code, output = -1, output + f"\n[{name} timed out after {timeout:.0f} s]"
    return Step(name, list(cmd), code, time.monotonic() - started, output)


def ros2_venv() -> Path:
    """The cached venv (created if needed)."""
    venv: Path = ros2env.ensure()
    return venv


def build_env(venv: Path | None = None, domain_id: int | None = None) -> dict[str, str]:
    """The process environment of the venv (see ``ros2env.environment``)."""
    env: dict[str, str] = ros2env.environment(venv or ros2_venv(), domain_id=domain_id)
    return env


def build_package(
    src_dir: Path,
    work_dir: Path,
    *,
    venv: Path | None = None,
    jobs: int = 2,
    extra_cmake_args: Sequence[str] = (),
) -> BuildResult:
    """Configure, build and install an ament_cmake package; stops at the first failure.

    The build tree is ``work_dir/build/<name>`` and the install prefix
    ``work_dir/install`` (a merged prefix, as colcon --merge-install makes).
    """
    venv = venv or ros2_venv()
    src_dir = Path(src_dir).resolve()
    work_dir = Path(work_dir).resolve()
    build_dir = work_dir / "build" / src_dir.name
    install_prefix = work_dir / "install"
    build_dir.mkdir(parents=True, exist_ok=True)
    env = build_env(venv)
    result = BuildResult(src_dir, build_dir, install_prefix)
    commands: list[tuple[str, list[str]]] = [
        (
            "configure",
            [
                "cmake",
                "-S",
                str(src_dir),
                "-B",
                str(build_dir),
                f"-DCMAKE_INSTALL_PREFIX={install_prefix}",
                "-DCMAKE_BUILD_TYPE=Release",
                "-DBUILD_TESTING=OFF",
                *ros2env.cmake_args(venv),
                *extra_cmake_args,
            ],
        ),
        ("build", ["cmake", "--build", str(build_dir), f"-j{jobs}"]),
        ("install", ["cmake", "--install", str(build_dir)]),
    ]
    for name, cmd in commands:
        step = run_step(name, cmd, env, timeout=1800.0)
        result.steps.append(step)
        if not step.ok:
            break
    return result


def build_msg_package(
    src_dir: Path,
    tmp_path: Path,
    *,
    venv: Path | None = None,
    jobs: int = 2,
) -> Path:
    """Build and install the interface package in src_dir; return the install prefix.

    Raises :class:`Ros2BuildError` (an AssertionError, so pytest shows it as a
    test failure) whose message holds the failing step's own output tail.
    """
    result = build_package(src_dir, tmp_path, venv=venv, jobs=jobs)
    failed = result.failed
    if failed is not None:
        raise Ros2BuildError(f"building {src_dir}: {failed.describe()}")
    return result.install_prefix


# --------------------------------------------------------------------------
# Validation in the venv's interpreter


_PACKAGE_XML_SCRIPT = r"""
import json, sys
from catkin_pkg.package import InvalidPackage, parse_package
warnings = []
try:
    pkg = parse_package(sys.argv[1], warnings=warnings)
    pkg.validate(warnings=warnings)
except InvalidPackage as exc:
    print(json.dumps({"error": str(exc)}))
    sys.exit(0)
names = lambda deps: sorted(d.name for d in deps)
print(json.dumps({
    "name": pkg.name,
    "version": pkg.version,
    "format": int(pkg.package_format),
    "build_type": pkg.get_build_type(),
    "buildtool_depends": names(pkg.buildtool_depends),
    "build_depends": names(pkg.build_depends),
    "build_export_depends": names(pkg.build_export_depends),
    "exec_depends": names(pkg.exec_depends),
    "test_depends": names(pkg.test_depends),
    "member_of_groups": sorted(g.name for g in pkg.member_of_groups),
    "licenses": [str(x) for x in pkg.licenses],
    "maintainers": [m.name for m in pkg.maintainers],
    "warnings": warnings,
}))
"""

_MSG_SCRIPT = r"""
import json, sys
from rosidl_adapter.parser import parse_message_file
package, paths = sys.argv[1], sys.argv[2:]
out = []
for path in paths:
    try:
        spec = parse_message_file(package, path)
    except Exception as exc:
        out.append({"path": path, "error": f"{type(exc).__name__}: {exc}"})
        continue
    out.append({
        "path": path,
        "package": spec.base_type.pkg_name,
        "name": spec.msg_name,
        "comment": spec.annotations.get("comment", []),
        "constants": [
            {"type": c.type, "name": c.name, "value": c.value} for c in spec.constants
        ],
        "fields": [
            {
                "type": str(f.type),
                "base_type": (
                    f"{f.type.pkg_name}/{f.type.type}" if f.type.pkg_name else f.type.type
                ),
                "name": f.name,
                "is_array": bool(f.type.is_array),
                "array_size": f.type.array_size,
                "is_primitive": f.type.is_primitive_type(),
                "comment": f.annotations.get("comment", []),
                "unit": f.annotations.get("unit"),
            }
            for f in spec.fields
        ],
    })
print(json.dumps(out))
"""


class InterfaceError(ValueError):
    """package.xml or a .msg file is invalid; the message is the parser's."""


def _venv_python_json(script: str, args: Sequence[str], venv: Path | None) -> Any:
    venv = venv or ros2_venv()
    step = run_step(
        "python",
        [str(ros2env.python_exe(venv)), "-c", script, *args],
        build_env(venv),
        timeout=120.0,
    )
    if not step.ok:
        raise RuntimeError(step.describe())
    return json.loads(step.output.strip().splitlines()[-1])


def validate_package_xml(path: Path, *, venv: Path | None = None) -> dict[str, Any]:
    """Parse and validate package.xml with catkin_pkg; return its main fields.

    Raises :class:`InterfaceError` with catkin_pkg's message when invalid.
    The result's ``warnings`` lists catkin_pkg's warnings (empty when clean).
    """
    info: dict[str, Any] = _venv_python_json(_PACKAGE_XML_SCRIPT, [str(path)], venv)
    if "error" in info:
        raise InterfaceError(f"{path}: {info['error']}")
    return info


def parse_msgs(
    paths: Sequence[Path],
    package_name: str | None = None,
    *,
    venv: Path | None = None,
) -> list[dict[str, Any]]:
    """Parse .msg files with rosidl_adapter in one venv process.

    package_name defaults to the name of the folder above ``msg/``.  Each
    result has ``name``, ``comment`` and ``fields`` (``type``, ``name``,
    ``is_array``, ``comment``, ``unit`` from a ``[unit]`` in the comment...);
    raises :class:`InterfaceError` for the first file rosidl_adapter rejects.
    """
    if not paths:
        return []
    package = package_name or Path(paths[0]).resolve().parent.parent.name
    specs: list[dict[str, Any]] = _venv_python_json(
        _MSG_SCRIPT, [package, *(str(p) for p in paths)], venv
    )
    for spec in specs:
        if "error" in spec:
            raise InterfaceError(f"{spec['path']}: {spec['error']}")
    return specs


def parse_msg(
    path: Path, package_name: str | None = None, *, venv: Path | None = None
) -> dict[str, Any]:
    """Parse one .msg file with rosidl_adapter (see :func:`parse_msgs`)."""
    return parse_msgs([path], package_name, venv=venv)[0]


_TYPE_HASH_SCRIPT = r"""
import json, sys, tempfile
from pathlib import Path
from rosidl_adapter.msg import convert_msg_to_idl
from rosidl_generator_type_description import generate_type_hash
package, share, paths = sys.argv[1], Path(sys.argv[2]), sys.argv[3:]
with tempfile.TemporaryDirectory() as tmp:
    root = Path(tmp)
    (root / "idl" / "msg").mkdir(parents=True)
    tuples = []
    for path in map(Path, paths):
        idl = convert_msg_to_idl(path.parent.resolve(), package, Path(path.name),
                                 root / "idl" / "msg")
        tuples.append(f"{root / 'idl'}:msg/{idl.name}")
    args = {"package_name": package, "output_dir": str(root / "out"), "idl_tuples": tuples,
            "include_paths": [f"{d}:{share / d}" for d in ("std_msgs", "builtin_interfaces")]}
    (root / "args.json").write_text(json.dumps(args))
    hashes = {}
    for written in generate_type_hash(str(root / "args.json")):
        top = json.loads(Path(written).read_text())["type_hashes"][0]
        hashes[top["type_name"].rsplit("/", 1)[1]] = top["hash_string"]
print(json.dumps(hashes))
"""


def type_hashes(
    paths: Sequence[Path], package_name: str, *, venv: Path | None = None
) -> dict[str, str]:
    """Message name -> RIHS01 type hash, as rosidl computes it in a package build: each .msg
    converted to .idl by rosidl_adapter, hashed by rosidl_generator_type_description against
    the venv's std_msgs and builtin_interfaces."""
    venv = venv or ros2_venv()
    share = ros2env.ament_prefix(venv) / "share"
    hashes: dict[str, str] = _venv_python_json(
        _TYPE_HASH_SCRIPT, [package_name, str(share), *(str(p) for p in paths)], venv
    )
    return hashes


# --------------------------------------------------------------------------
# Consumers of a built package


def prefix_env(
    install_prefix: Path, *, venv: Path | None = None, domain_id: int | None = None
) -> dict[str, str]:
    """Environment of the venv with install_prefix added (libs, Python, ament)."""
    env: dict[str, str] = ros2env.add_prefix(build_env(venv, domain_id), install_prefix)
    return env


def build_cpp_check(
    install_prefix: Path,
    work_dir: Path,
    *,
    package: str = FIXTURE_MSG_PACKAGE.name,
    venv: Path | None = None,
    jobs: int = 2,
) -> tuple[BuildResult, Path]:
    """Compile tests/ros2/cpp with plain CMake against a built message package.

    Returns the build result and the path of the test executable.
    """
    venv = venv or ros2_venv()
    build_dir = Path(work_dir).resolve() / "cpp-build"
    env = prefix_env(install_prefix, venv=venv)
    result = BuildResult(CPP_TEST_DIR, build_dir, install_prefix)
    for name, cmd in (
        (
            "configure",
            [
                "cmake",
                "-S",
                str(CPP_TEST_DIR),
                "-B",
                str(build_dir),
                "-DCMAKE_BUILD_TYPE=Release",
                f"-DMSG_PREFIX={install_prefix}",
                f"-DMSG_PACKAGE={package}",
                f"-DROS_PREFIX={ros2env.ament_prefix(venv)}",
            ],
        ),
        ("build", ["cmake", "--build", str(build_dir), f"-j{jobs}"]),
    ):
        step = run_step(name, cmd, env, timeout=900.0)
        result.steps.append(step)
        if not step.ok:
            break
    return result, build_dir / "msg_roundtrip"
