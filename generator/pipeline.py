"""The pipeline in one direction: load -> validate (schema, URDF semantics) -> model ->
kinematics -> render; the one place that runs the stages in order.

`describe(path)` is what every command starts from; it returns the model (or None) and
every diagnostic found on the way, never raising for a problem in the user's files.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from generator.base.diagnostics import Diagnostic, Severity, has_errors
from generator.base.errors import UsageError
from generator.render.output import OutputSet
from generator.source.load import SourceDoc, UrdfLoadError, expand, load_yaml

if TYPE_CHECKING:  # the stages import CasADi, Pinocchio and Jinja: only when describing
    from generator.kinematics.derive import Kinematics
    from generator.model.robot import Robot
    from generator.source.urdf import UrdfFacts

DESCRIPTION_FILE = "robot.yaml"


@dataclass(frozen=True)
class Described:
    source: Path
    robot: Robot | None
    diagnostics: tuple[Diagnostic, ...]
    kinematics: Kinematics | None = None
    # Errors of the hardware section that did not stop the model (describe's
    # hardware_errors_stop=False); also in `diagnostics`.
    deferred: tuple[Diagnostic, ...] = ()

    @property
    def ok(self) -> bool:
        return self.robot is not None and not has_errors(list(self.diagnostics))

    @property
    def geometry_ok(self) -> bool:
        """Valid but for the deferred hardware errors: what `kinematics` needs."""
        deferred = set(map(id, self.deferred))
        return self.robot is not None and not has_errors(
            [d for d in self.diagnostics if id(d) not in deferred])


def resolve_description(path: Path) -> Path:
    """A robot directory or its robot.yaml -> the robot.yaml; UsageError when absent."""
    candidate = path / DESCRIPTION_FILE if path.is_dir() else path
    if not candidate.is_file():
        raise UsageError(f"no robot description at {path} (expected a directory containing "
                         f"{DESCRIPTION_FILE}, or the file itself)")
    return candidate


def discover(robots_dir: Path) -> list[Path]:
    """Every robots/*/robot.yaml, sorted by name."""
    return sorted(robots_dir.glob(f"*/{DESCRIPTION_FILE}"))


def describe(path: Path, hardware_errors_stop: bool = True) -> Described:
    """Load, check and model the description at `path`, then derive its kinematics. With
    `hardware_errors_stop` False (the `kinematics` command) an incomplete hardware section is
    reported but does not stop the model: the geometry does not depend on it."""
    from generator.kinematics.derive import derive
    from generator.model.robot import build
    from generator.source import schema
    from generator.validate import checks, hardware_checks

    source = resolve_description(path).resolve()
    doc, diagnostics = load_yaml(source)
    if diagnostics:
        return Described(source, None, tuple(diagnostics))
    schema_errors = schema.validate(doc)
    if schema_errors:
        return Described(source, None, tuple(schema_errors))
    data = schema.with_defaults(doc.data)
    found = checks.check_before_urdf(doc, data)
    facts = _urdf_facts(doc, data, found)
    if facts is None:
        return Described(source, None, tuple(found))
    found += checks.check(doc, data, facts)
    hardware, table = hardware_checks.checked(doc, data, facts)
    if has_errors(found) or (hardware_errors_stop and has_errors(hardware)):
        return Described(source, None, tuple(found + hardware))
    found += hardware
    robot = build(data, doc, facts, source, table)
    kinematics = derive(robot)
    found += kinematics.diagnostics
    deferred = tuple(d for d in hardware if d.is_error)
    return Described(source, robot, tuple(found), kinematics, deferred)


def _urdf_facts(doc: SourceDoc, data: dict[str, object], found: list[Diagnostic]) \
        -> UrdfFacts | None:
    from generator.source.urdf import UrdfParseError, parse_urdf

    urdf = data["urdf"]
    assert isinstance(urdf, dict)
    if found:
        return None
    base = doc.file.parent
    file = base / urdf["file"]
    packages = {name: (base / rel).resolve() for name, rel in urdf["packages"].items()}
    try:
        expanded = expand(file, urdf["args"], packages)
    except UrdfLoadError as exc:
        if exc.where is not None:  # in a xacro file: shown there
            found.append(Diagnostic(exc.where[0], exc.where[1], "", str(exc)))
        else:
            found.append(Diagnostic(doc.file, doc.mark(("urdf", "file")), "urdf.file",
                                    f"cannot load {urdf['file']!r}: {exc}"))
        return None
    try:
        return parse_urdf(expanded.text, expanded.source)
    except UrdfParseError as exc:
        found.extend(expanded.source.diagnostic(p) for p in exc.problems)
        return None


def robots_for_files(files: list[Path], robots_dir: Path) -> list[Path]:
    """The robot descriptions affected by a list of changed files (pre-commit passes them):
    a file below robots/<name>/ or generated/<name>/ belongs to robot <name>; anything else
    (schema, templates, a message package) may affect every robot."""
    everyone = discover(robots_dir)
    names = {p.parent.name: p for p in everyone}
    found: dict[str, Path] = {}
    for file in files:
        parts = file.as_posix().split("/")
        owner = next((parts[i + 1] for i in range(len(parts) - 1)
                      if parts[i] in (robots_dir.name, "generated") and parts[i + 1] in names),
                     None)
        if owner is None:
            return everyone
        found[owner] = names[owner]
    return sorted(found.values())


def warm() -> None:
    """Load what describing and rendering any robot needs before the first one: every stage's
    modules (casadi, pinocchio, numpy, jinja2 with them), the schema's validator and every
    compiled template. Called before forking workers, which then inherit it instead of each
    loading its own (about a second per worker, more on a busy machine)."""
    import pinocchio  # noqa: F401  (imported where the wheel geometry is proved)

    from generator.kinematics import derive  # noqa: F401
    from generator.model import robot  # noqa: F401
    from generator.render import assemble  # noqa: F401
    from generator.render.environment import compile_templates
    from generator.source import schema, urdf  # noqa: F401
    from generator.validate import checks, hardware_checks  # noqa: F401

    schema.warm()
    compile_templates()


def describe_and_render(path: Path) -> tuple[Described, OutputSet | None]:
    """One robot from description to rendered files (a unit of work for a process pool)."""
    from generator.render.assemble import robot_output

    result = describe(path)
    robot = result.robot
    if not result.ok or robot is None or result.kinematics is None:
        return result, None
    made = robot_output(robot, result.kinematics)
    if any(d.severity is not Severity.INFO for d in result.diagnostics):
        # Warnings are printed by every run: without a record of its inputs the robot is
        # described every time.
        return result, OutputSet(made.folder, made.files)
    return result, made
