"""The `mulinex-gen` command line: parse arguments, run the pipeline, map results to exit codes.

Exit codes: 0 success, 1 a description is invalid (or generated files are out of date),
2 the tool was called wrongly (bad arguments, missing files).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from generator import __version__, output, plot, report, schema, schema_doc
from generator.assemble import outputs
from generator.diagnostics import Severity, display_path, sort_key
from generator.load import UsageError
from generator.output import OutputError, OutputSet
from generator.pipeline import Described, describe, discover

EXIT_OK, EXIT_INVALID, EXIT_USAGE = 0, 1, 2


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mulinex-gen",
        description="Validate Mulinex robot descriptions and generate their tailored "
        "ros2_control controller packages.",
        epilog="Exit codes: 0 ok, 1 invalid description or out-of-date output, 2 usage error.",
    )
    parser.add_argument("--version", action="version", version=f"mulinex-gen {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    validate = sub.add_parser("validate", help="check descriptions against the schema and URDF",
                              description="Check robot descriptions: the schema, then the "
                              "URDF. Prints every problem as file:line:col: path: message.")
    _add_paths(validate)
    validate.add_argument("--dump-model", action="store_true",
                          help="print the typed model of each valid robot as JSON")
    validate.add_argument("-v", "--verbose", action="store_true",
                          help="also print informational notes")

    kin = sub.add_parser("kinematics", help="wheel geometry, IK/FK and their checks",
                         description="Derive the wheel kinematics from the URDF (Pinocchio), "
                         "build the closed-form IK/FK (CasADi) and check them against each "
                         "other. Exit 1 when a check fails or a declared value disagrees.")
    kin.add_argument("path", type=Path, metavar="PATH", help="robot directory or robot.yaml")
    kin.add_argument("--json", action="store_true", help="print one JSON object")
    kin.add_argument("--plot", type=Path, metavar="FILE.svg",
                     help="write a top view of the wheel layout as SVG")

    gen = sub.add_parser("generate", help="write the controller and message packages",
                         description="Validate, then render everything in memory and write "
                         "only the files whose bytes changed (atomically). Writes nothing when "
                         "any description is invalid.")
    _add_paths(gen)
    gen.add_argument("--out", type=Path, default=Path("generated"), metavar="DIR",
                     help="output directory (default: generated)")
    chk = sub.add_parser("check", help="exit 1 with a diff when generated files are out of date",
                         description="Render in memory and compare with --out: exit 0 when up "
                         "to date, 1 with a unified diff when not, 2 on usage errors.")
    _add_paths(chk)
    chk.add_argument("--out", type=Path, default=Path("generated"), metavar="DIR",
                     help="output directory (default: generated)")

    sch = sub.add_parser("schema", help="print the JSON Schema of robot.yaml",
                         description="Print the JSON Schema (draft 2020-12) of the description "
                         "format, or with --markdown the format reference included in README.")
    sch.add_argument("--markdown", action="store_true",
                     help="print the format reference as a Markdown table")
    return parser


def _add_paths(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("paths", nargs="*", type=Path, metavar="PATH",
                        help="robot directory or robot.yaml (default: every robots/*/robot.yaml)")


def _targets(paths: list[Path]) -> list[Path]:
    if paths:
        return paths
    found = discover(Path("robots"))
    if not found:
        raise UsageError("no robots/*/robot.yaml below the current directory; pass PATH")
    return found


def _print_diagnostics(results: Sequence[Described], verbose: bool) -> None:
    for result in results:
        for d in sorted(result.diagnostics, key=sort_key):
            if d.severity is Severity.INFO and not verbose:
                continue
            print(d.format(), file=sys.stderr)


def _summary(result: Described) -> str:
    robot = result.robot
    assert robot is not None
    wheels = robot.wheels
    drive = f"{len(wheels.wheels)} wheels {wheels.drive}" if wheels.wheels else "no wheels"
    return f"ok: {display_path(result.source.parent)} ({drive}, {len(robot.joints)} joints)"


def cmd_validate(args: argparse.Namespace) -> int:
    results = [describe(p) for p in _targets(args.paths)]
    _print_diagnostics(results, args.verbose)
    if args.dump_model:
        models = {r.robot.name: r.robot.to_json() for r in results if r.robot is not None}
        print(json.dumps(models, indent=2, sort_keys=False))
    else:
        for result in results:
            if result.ok:
                print(_summary(result))
    return EXIT_OK if all(r.ok for r in results) else EXIT_INVALID


def cmd_schema(args: argparse.Namespace) -> int:
    if args.markdown:
        sys.stdout.write(schema_doc.markdown(schema.schema()))
    else:
        print(json.dumps(schema.schema(), indent=2))
    return EXIT_OK


def cmd_kinematics(args: argparse.Namespace) -> int:
    result = describe(args.path)
    robot, kin = result.robot, result.kinematics
    if robot is None or kin is None:
        _print_diagnostics([result], verbose=False)
        return EXIT_INVALID
    if args.json:
        print(json.dumps(report.kinematics_json(robot, kin, result.diagnostics), indent=2))
    else:
        _print_diagnostics([result], verbose=True)
        print(report.kinematics_text(robot, kin))
    if args.plot is not None:
        if not kin.geometry:
            raise UsageError(f"{robot.name} has no wheel kinematics to plot (drive: "
                             f"{kin.drive})")
        report.write_text(args.plot, plot.wheel_layout_svg(robot, kin))
    return EXIT_OK if result.ok else EXIT_INVALID


def _render_all(paths: list[Path]) -> list[OutputSet] | None:
    results = [describe(p) for p in _targets(paths)]
    _print_diagnostics(results, verbose=False)
    if not all(r.ok for r in results):
        return None
    valid = [(r.robot, r.kinematics) for r in results
             if r.robot is not None and r.kinematics is not None]
    return outputs(valid)


def cmd_generate(args: argparse.Namespace) -> int:
    sets = _render_all(args.paths)
    if sets is None:
        print("mulinex-gen: nothing written (fix the errors above)", file=sys.stderr)
        return EXIT_INVALID
    result = output.write(args.out, sets)
    for path in result.kept:
        print(f"kept: {args.out / path} (obsolete, but modified by hand)", file=sys.stderr)
    print(f"{args.out}: {len(result.written)} written, {len(result.unchanged)} unchanged, "
          f"{len(result.removed)} removed")
    return EXIT_OK


def cmd_check(args: argparse.Namespace) -> int:
    sets = _render_all(args.paths)
    if sets is None:
        return EXIT_INVALID
    differences = output.check(args.out, sets)
    for d in differences:
        sys.stdout.write(d.diff)
    if differences:
        print(f"mulinex-gen: {len(differences)} generated file(s) out of date in {args.out}; "
              f"run `mulinex-gen generate{''.join(' ' + str(p) for p in args.paths)}"
              f"{'' if args.out == Path('generated') else ' --out ' + str(args.out)}`",
              file=sys.stderr)
        return EXIT_INVALID
    print(f"{args.out}: up to date")
    return EXIT_OK


COMMANDS = {"validate": cmd_validate, "kinematics": cmd_kinematics, "generate": cmd_generate,
            "check": cmd_check, "schema": cmd_schema}


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except (UsageError, OutputError) as exc:
        print(f"mulinex-gen: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # e.g. `mulinex-gen schema | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_OK
