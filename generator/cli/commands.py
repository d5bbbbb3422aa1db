"""The CLI's commands: each runs pipeline stages and maps the outcome to an exit code.

Exit codes: 0 success, 1 an invalid description (or out-of-date output), 2 a usage error.
UsageError / OutputError raised here are turned into exit code 2 by cli.main.
"""

from __future__ import annotations

import argparse
import functools
import gc
import json
import multiprocessing
import os
import sys
import xml.etree.ElementTree as ET
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from generator.base import naming
from generator.base.diagnostics import Diagnostic, Severity, display_path
from generator.base.errors import UsageError
from generator.cli import report
from generator.cli.console import Console
from generator.pipeline import (
    DESCRIPTION_FILE,
    Described,
    describe,
    describe_and_render,
    discover,
    resolve_description,
    robots_for_files,
    warm,
)
from generator.render import fresh, output
from generator.render.output import OutputSet
from generator.source.load import UrdfLoadError, load_yaml

# The stages behind these import CasADi, Pinocchio, NumPy or Jinja: each command imports what
# it uses, so that a `check` of unchanged robots starts as fast as the interpreter.
if TYPE_CHECKING:
    from generator.integrate.description_view import DescriptionView

EXIT_OK, EXIT_INVALID, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3
DEFAULT_ROBOTS = Path("robots")


def _targets(paths: list[Path]) -> list[Path]:
    """The descriptions to work on, each once: `robots/x` and `robots/x/robot.yaml` (or a
    shell glob matching both) are one robot, reported and generated once."""
    if not paths:
        paths = discover(DEFAULT_ROBOTS)
        if not paths:
            raise UsageError("no robots/*/robot.yaml below the current directory; pass PATH")
    unique: dict[Path, Path] = {}
    for path in paths:
        unique.setdefault(resolve_description(path).resolve(), path)
    return list(unique.values())


def _summary(result: Described) -> str:
    robot = result.robot
    assert robot is not None
    wheels = robot.wheels
    drive = f"{len(wheels.wheels)} wheels {wheels.drive}" if wheels.wheels else "no wheels"
    return f"{display_path(result.source.parent)} ({drive}, {len(robot.joints)} joints)"


def _describe_all(con: Console, paths: list[Path], show_info: bool = False) -> list[Described]:
    results = [describe(p) for p in _targets(paths)]
    con.diagnostics([d for r in results for d in r.diagnostics], show_info)
    return results


def validate(con: Console, args: argparse.Namespace) -> int:
    results = _describe_all(con, args.paths)
    if args.dump_model:
        models = {r.robot.name: r.robot.to_json() for r in results if r.robot is not None}
        print(json.dumps(models, indent=2))
    else:
        for result in results:
            if result.ok:
                con.ok(_summary(result))
    return EXIT_OK if all(r.ok for r in results) else EXIT_INVALID


def kinematics(con: Console, args: argparse.Namespace) -> int:
    from generator.kinematics import posture_report
    from generator.render import plot, posture_plot

    # The geometry comes first when describing a robot: motor ids may be filled in later.
    result = describe(args.path, hardware_errors_stop=False)
    robot, kin = result.robot, result.kinematics
    if robot is None or kin is None:
        con.diagnostics(result.diagnostics)
        return EXIT_INVALID
    asked = posture_report.requested(robot, kin,
                                     (args.posture or []) if result.geometry_ok else [])
    if args.json:
        out = report.kinematics_json(robot, kin, result.diagnostics)
        print(json.dumps({**out, **posture_report.json_sections(robot, kin, asked)}, indent=2))
    else:
        con.diagnostics(result.diagnostics, show_info=True)
        con.say(report.kinematics_text(robot, kin))
        for section in posture_report.text_sections(robot, kin, asked):
            con.say(section)
    if args.plot is not None:
        if not kin.geometry:
            raise UsageError(f"{robot.name} has no wheel kinematics to plot (drive: "
                             f"{kin.drive})")
        svg = posture_plot.postures_svg(robot, kin, asked.results) if asked.results else \
            plot.wheel_layout_svg(robot, kin)
        report.write_text(args.plot, svg)
    if result.deferred and not args.json:
        con.say(f"note: {len(result.deferred)} error(s) of the hardware section above do not "
                "affect the kinematics; `validate` and `generate` refuse them")
    return EXIT_OK if result.geometry_ok else EXIT_INVALID


@dataclass(frozen=True)
class _Rendered:
    """What the commands keep of one described robot (its model is dropped: memory stays flat
    over many robots, and a worker process sends back little)."""

    diagnostics: tuple[Diagnostic, ...]
    ok: bool
    messages_package: str | None
    output: OutputSet | None  # spooled


def _render_one(spool: Path, keep_info: bool, target: Path) -> _Rendered:
    """One robot described and rendered, its files in `spool`; its infos kept only when they
    will be shown (they are most of what a robot leaves in memory)."""
    result, made = describe_and_render(target)
    package = result.robot.ros.messages_package if result.robot is not None else None
    shown = tuple(d for d in result.diagnostics if keep_info or d.severity is not Severity.INFO)
    return _Rendered(shown, result.ok, package,
                     output.spooled(spool, made) if made is not None else None)


def _render_all(con: Console, paths: list[Path], spool: output.Spool, jobs: int = 1,
                out: Path | None = None) -> list[OutputSet] | None:
    """Describe and render every robot, in `jobs` processes (0: one per CPU), the files parked
    in `spool`. Nothing is returned when any description is invalid (so nothing gets written).
    With `out`, a robot whose folder there was generated from exactly its current inputs is
    taken from disk (render/fresh.py) instead; not with --verbose, which shows what describing
    says."""
    targets = _targets(paths)
    kept: dict[Path, OutputSet] = {}
    if out is not None and not con.verbose:
        for target in targets:
            found = fresh.fresh_robot(out, resolve_description(target))
            if found is not None:
                kept[target] = found
    todo = [t for t in targets if t not in kept]
    done = _describe_and_render(todo, spool.root, jobs, con.verbose) if todo else []
    con.diagnostics([d for result in done for d in result.diagnostics])
    if not all(result.ok for result in done):
        return None
    described = {r.messages_package for r in done if r.messages_package is not None}
    sets = [r.output for r in done if r.output is not None] + list(kept.values())
    packages = described | {p for s in kept.values() if (p := fresh.messages_package(s))}
    return [*sorted(sets, key=lambda s: s.folder),
            *(_messages(out, p, p in described) for p in sorted(packages))]


def _describe_and_render(targets: list[Path], spool: Path, jobs: int,
                         keep_info: bool) -> list[_Rendered]:
    workers = (os.cpu_count() or 1) if jobs == 0 else jobs
    work = functools.partial(_render_one, spool, keep_info)
    if workers > 1 and len(targets) > 1:
        warm()
        _settle()
        context = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=min(workers, len(targets)),
                                 mp_context=context) as pool:
            return list(pool.map(work, targets,
                                 chunksize=max(1, len(targets) // (4 * workers))))
    done = []
    for i, target in enumerate(targets):
        done.append(work(target))
        if i == 0 and len(targets) > 1:
            _settle()
    return done


def _settle() -> None:
    """What is loaded once it can describe and render a robot (the stages' modules, CasADi,
    Pinocchio, the compiled templates: most of the process's objects) stays until the end:
    moved out of the garbage collector's way, so that its full collections, which a run over
    many robots triggers again and again, stop walking it (gc.freeze; before a fork, the
    workers' copies of it also stay shared)."""
    gc.collect()
    gc.freeze()


def _messages(out: Path | None, package: str, render_it: bool) -> OutputSet:
    """A message package's output set: from disk when only unchanged robots use it."""
    found = fresh.fresh_messages(out, package) if out is not None and not render_it else None
    if found is not None:
        return found
    from generator.render.assemble import messages_output

    return messages_output(package)


def _folders(items: list[str]) -> dict[str, int]:
    counts: dict[str, int] = {}
    for path in items:
        folder = path.split("/", 1)[0]
        counts[folder] = counts.get(folder, 0) + 1
    return counts


def generate(con: Console, args: argparse.Namespace) -> int:
    with output.Spool() as spool:
        return _generate(con, args, spool)


def _generate(con: Console, args: argparse.Namespace, spool: output.Spool) -> int:
    sets = _render_all(con, args.paths, spool, args.jobs, args.out)
    if sets is None:
        con.problem("mulinex-gen: nothing written (fix the errors above)")
        return EXIT_INVALID
    result = output.write(args.out, sets, consume=True)  # the spool is not read again
    for path in result.kept:
        con.problem(f"kept: {args.out / path} (no longer generated, but modified by hand)")
    for path in result.cleaned:
        con.detail(f"  removed {args.out / path} (temporary file of an interrupted run)")
    written, unchanged = result.written.by_folder(), result.unchanged.by_folder()
    removed = _folders(result.removed)
    con.table([[f"{args.out}/{s.folder}", f"{len(s.files)} files",
                f"{written.get(s.folder, 0)} written", f"{unchanged.get(s.folder, 0)} unchanged",
                f"{removed.get(s.folder, 0)} removed"] for s in sets])
    con.say(f"{args.out}: {len(result.written)} written, {len(result.unchanged)} unchanged, "
            f"{len(result.removed)} removed")
    if con.verbose:  # not a path made per written file otherwise
        for path in result.written:
            con.detail(f"  wrote {args.out / path}")
    return EXIT_OK


def check(con: Console, args: argparse.Namespace) -> int:
    paths = list(args.paths)
    if args.changed_files:
        paths = robots_for_files(paths, DEFAULT_ROBOTS)
        if not paths:
            con.say("no robot descriptions among the changed files")
            return EXIT_OK
    with output.Spool() as spool:
        sets = _render_all(con, paths, spool, args.jobs, args.out)
        if sets is None:
            return EXIT_INVALID
        differences = output.check(args.out, sets)
    for d in differences:
        sys.stdout.write(d.diff)
    if differences:
        where = "" if args.out == Path("generated") else f" --out {args.out}"
        names = "".join(f" {p}" for p in paths) if args.paths else ""
        con.problem(f"mulinex-gen: {len(differences)} generated file(s) out of date in "
                    f"{args.out}; run `mulinex-gen generate{names}{where}`")
        return EXIT_INVALID
    con.say(f"{args.out}: up to date ({sum(len(s.files) for s in sets)} files)")
    return EXIT_OK


def _pairs(items: list[str], what: str) -> dict[str, str]:
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise UsageError(f"{what} {item!r} is not KEY=VALUE")
        out[key] = value
    return out


def _new_target(robots_dir: Path, name: str, force: bool) -> Path:
    problem = naming.robot_name_problem(name)
    if problem:
        raise UsageError(f"robot name {name!r} {problem}")
    target = robots_dir / name / DESCRIPTION_FILE
    if target.exists() and not force:
        raise UsageError(f"{target} exists; pass --force to overwrite it")
    return target


def _write_description(con: Console, target: Path, view: DescriptionView) -> Described:
    from generator.render.environment import render

    output.atomic_write(target, render("description/robot.yaml.j2", v=view).encode("utf-8"))
    con.say(f"wrote {display_path(target)}")
    result = describe(target)
    con.diagnostics(result.diagnostics)
    if result.ok:
        con.ok(_summary(result))
    return result


def new(con: Console, args: argparse.Namespace) -> int:
    from generator.integrate.scaffold import scaffold
    from generator.source.urdf import UrdfParseError

    target = _new_target(args.robots_dir, args.name, args.force)
    if not args.urdf.is_file():
        raise UsageError(f"no URDF/xacro at {args.urdf}")
    packages = {k: Path(v).resolve() for k, v in _pairs(args.package, "--package").items()}
    try:
        made = scaffold(args.name, args.urdf, _pairs(args.xacro_arg, "--xacro-arg"), packages,
                        args.drive, target)
    except (UrdfLoadError, UrdfParseError) as exc:
        con.problem(f"{display_path(args.urdf)}: cannot load: {exc}")
        return EXIT_INVALID
    result = _write_description(con, target, made.view)
    for guess in made.guesses:
        con.problem(f"needs you: {guess}")
    return EXIT_OK if result.ok and not made.guesses else EXIT_INVALID


def import_params(con: Console, args: argparse.Namespace) -> int:
    from generator.integrate import migrate

    target = _new_target(args.robots_dir, args.name, args.force)
    doc, problems = load_yaml(args.config)
    if problems:
        con.diagnostics(problems)
        return EXIT_INVALID
    packages = {k: Path(v).resolve() for k, v in _pairs(args.package, "--package").items()}
    try:
        made = migrate.import_params(doc, args.controller, args.name, args.urdf, packages, target)
    except migrate.MigrationError as exc:
        con.problem(f"{display_path(args.config)}:1:1: {exc}")
        return EXIT_INVALID
    for name in made.unknown:
        con.problem(f"not imported: {name} (no description key; listed at the end of the file)")
    result = _write_description(con, target, made.view)
    return EXIT_OK if result.ok else EXIT_INVALID


def import_hardware(con: Console, args: argparse.Namespace) -> int:
    from generator.integrate import hardware_import

    target = resolve_description(args.path)
    doc, problems = load_yaml(target)
    if problems:
        con.diagnostics(problems)
        return EXIT_INVALID
    for source in args.sources:
        if not source.is_file():
            raise UsageError(f"no URDF/xacro at {source}")
    packages = {k: Path(v).resolve() for k, v in _pairs(args.package, "--package").items()}
    try:
        made = hardware_import.import_hardware(doc, [s.resolve() for s in args.sources],
                                               _pairs(args.xacro_arg, "--xacro-arg"),
                                               packages, args.system,
                                               _pairs(args.joint, "--joint"))
    except (UrdfLoadError, hardware_import.HardwareImportError, ET.ParseError) as exc:
        names = ", ".join(display_path(s) for s in args.sources)
        con.problem(f"{names}: cannot import: {exc}")
        return EXIT_INVALID
    for line in made.unmapped:
        con.problem(f"not imported: {line}")
    for line in made.notes:
        con.detail(f"note: {line}")
    if args.print_only:
        sys.stdout.write(made.block)
        return EXIT_OK
    text = target.read_text(encoding="utf-8")
    output.atomic_write(target, hardware_import.replace_block(text, doc, made.block)
                        .encode("utf-8"))
    con.say(f"wrote the hardware section of {display_path(target)}")
    result = describe(target)
    con.diagnostics(result.diagnostics)
    if result.ok:
        con.ok(_summary(result))
    return EXIT_OK if result.ok else EXIT_INVALID


def schema_cmd(con: Console, args: argparse.Namespace) -> int:
    from generator.source import schema, schema_doc

    if args.markdown:
        sys.stdout.write(schema_doc.markdown(schema.schema()))
    else:
        print(json.dumps(schema.schema(), indent=2))
    return EXIT_OK
