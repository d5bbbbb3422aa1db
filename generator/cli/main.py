"""The `mulinex-gen` command line: parse arguments and dispatch to generator.cli.commands.

Exit codes: 0 success, 1 a description is invalid (or generated files are out of date),
2 the tool was called wrongly (bad arguments, missing files, unsafe output paths).
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
from collections.abc import Callable, Sequence
from functools import cache
from pathlib import Path

from generator import __version__
from generator.base.errors import UsageError
from generator.cli import commands
from generator.cli.console import Console
from generator.model import drives
from generator.render.output import OutputError


@cache
def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mulinex-gen",
        description="Validate Mulinex robot descriptions and generate their tailored "
        "ros2_control controller packages.",
        epilog="Exit codes: 0 ok, 1 invalid description or out-of-date output, 2 usage error.",
    )
    parser.add_argument("--version", action="version", version=f"mulinex-gen {__version__}")
    common = argparse.ArgumentParser(add_help=False)
    talk = common.add_mutually_exclusive_group()
    talk.add_argument("-q", "--quiet", action="store_true", help="print only problems")
    talk.add_argument(
        "-v",
        "--verbose",
        action="store_true",
        help="also print informational notes and every file written",
    )
    common.add_argument(
        "--color",
        choices=("auto", "always", "never"),
        default="auto",
        help="colour the output (default: auto = only on a terminal)",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    validate = sub.add_parser(
        "validate",
        parents=[common],
        help="check descriptions against the schema and URDF",
        description="Check robot descriptions: the schema, then the "
        "URDF. Prints every problem as file:line:col: path: message.",
    )
    _add_paths(validate)
    validate.add_argument(
        "--dump-model",
        action="store_true",
        help="print the typed model of each valid robot as JSON",
    )

    kin = sub.add_parser(
        "kinematics",
        parents=[common],
        help="wheel geometry, IK/FK and their checks",
        description="Derive the wheel kinematics from the URDF (Pinocchio), "
        "build the closed-form IK/FK (CasADi) and check them against each "
        "other. Exit 1 when a check fails or a declared value disagrees.",
    )
    kin.add_argument("path", type=Path, metavar="PATH", help="robot directory or robot.yaml")
    kin.add_argument("--json", action="store_true", help="print one JSON object")
    kin.add_argument(
        "--plot", type=Path, metavar="FILE.svg",
        help="write a top view of the wheel layout as SVG (with --posture: one panel per posture, "
        "side by side)",
    )
    kin.add_argument(
        "--posture", nargs="+", action="append", metavar="JOINT=VALUE|NAME",
        help="also evaluate the geometry, J and its conditioning at this posture: joint=value "
        "pairs and/or the name of a description posture (its targets); joints not given stay "
        "at the nominal posture. Repeat for several postures",
    )

    gen = sub.add_parser(
        "generate",
        parents=[common],
        help="write the controller and message packages",
        description="Validate, then render everything in memory and write "
        "only the files whose bytes changed (atomically). Writes nothing when "
        "any description is invalid.",
    )
    _add_paths(gen)
    gen.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                     help="describe and render robots in N processes (0: one per CPU)")
    gen.add_argument(
        "--out",
        type=Path,
        default=Path("generated"),
        metavar="DIR",
        help="output directory (default: generated)",
    )
    chk = sub.add_parser(
        "check",
        parents=[common],
        help="exit 1 with a diff when generated files are out of date",
        description="Render in memory and compare with --out: exit 0 when up "
        "to date, 1 with a unified diff when not, 2 on usage errors.",
    )
    _add_paths(chk)
    chk.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                     help="describe and render robots in N processes (0: one per CPU)")
    chk.add_argument(
        "--changed-files",
        action="store_true",
        help="PATHs are changed files (e.g. from pre-commit): check the robots they belong to",
    )
    chk.add_argument(
        "--out",
        type=Path,
        default=Path("generated"),
        metavar="DIR",
        help="output directory (default: generated)",
    )

    new = sub.add_parser(
        "new",
        parents=[common],
        help="write robots/NAME/robot.yaml guessed from a URDF/xacro",
        description="Scaffold a description from a URDF/xacro: base link, drive "
        "wheels and their positions, drive type, joints. Every guess is a "
        "comment in the written file, which is validated right away.",
    )
    new.add_argument("name", metavar="NAME", help="robot name (lower snake_case)")
    new.add_argument("--urdf", type=Path, required=True, metavar="FILE", help="URDF or xacro")
    new.add_argument(
        "--xacro-arg",
        action="append",
        default=[],
        metavar="K=V",
        help="xacro argument (repeatable)",
    )
    new.add_argument(
        "--drive", choices=drives.NAMES, help="drive type (default: guessed)"
    )
    _add_writer_options(new)

    imp = sub.add_parser(
        "import-params",
        parents=[common],
        help="convert an omni_controller parameter file",
        description="Write robots/NAME/robot.yaml from an existing parameter "
        "file of the hand-written omni_controller (ROS parameters YAML). Every "
        "seed parameter maps; unknown ones are reported.",
    )
    imp.add_argument("config", type=Path, metavar="CONFIG.yaml", help="ROS parameter file")
    imp.add_argument("--name", required=True, help="robot name (lower snake_case)")
    imp.add_argument("--urdf", type=Path, required=True, metavar="FILE", help="URDF or xacro")
    imp.add_argument(
        "--controller",
        default="omni_controller",
        help="section of the controller in CONFIG (default: omni_controller)",
    )
    _add_writer_options(imp)

    imh = sub.add_parser(
        "import-hardware",
        parents=[common],
        help="read an existing <ros2_control> tag into a description's hardware section",
        description="Replace the hardware section of PATH (robots/NAME or its robot.yaml) by "
        "the pi3hat plugin's settings in the <ros2_control> tag of a URDF/xacro: hardware "
        "params, motors (id, bus, gains, limits, second encoder, resolutions) and "
        "distributors. What cannot be mapped is reported; the result is validated.",
    )
    imh.add_argument("path", type=Path, metavar="PATH", help="robot directory or robot.yaml")
    imh.add_argument("--from", dest="sources", type=Path, required=True, action="append",
                     metavar="FILE", help="URDF or xacro with the <ros2_control> tag "
                     "(repeatable: e.g. the legs' tag and the wheels' tag)")
    imh.add_argument("--xacro-arg", action="append", default=[], metavar="K=V",
                     help="xacro argument (repeatable)")
    imh.add_argument("--package", action="append", default=[], metavar="PKG=DIR",
                     help="resolve $(find PKG) to DIR (repeatable)")
    imh.add_argument("--system", metavar="NAME",
                     help="the <ros2_control name=...> to read (default: the pi3hat one)")
    imh.add_argument("--joint", action="append", default=[], metavar="TAG=JOINT",
                     help="read the tag's <joint name=TAG> as the description's JOINT "
                     "(repeatable), e.g. LF_WHEEL=LF_WHEEL_JNT")
    imh.add_argument("--print", dest="print_only", action="store_true",
                     help="print the new hardware section instead of writing it")

    sch = sub.add_parser(
        "schema",
        parents=[common],
        help="print the JSON Schema of robot.yaml",
        description="Print the JSON Schema (draft 2020-12) of the description "
        "format, or with --markdown the format reference included in docs/format.md.",
    )
    sch.add_argument(
        "--markdown", action="store_true", help="print the format reference as a Markdown table"
    )
    return parser


def _add_writer_options(parser: argparse.ArgumentParser) -> None:
    """Options of the commands that write a description (new, import-params)."""
    parser.add_argument("--package", action="append", default=[], metavar="PKG=DIR",
                        help="resolve $(find PKG) to DIR (repeatable)")
    parser.add_argument("--robots-dir", type=Path, default=Path("robots"), metavar="DIR",
                        help="where robots/NAME/ is created (default: robots)")
    parser.add_argument("--force", action="store_true", help="overwrite an existing robot.yaml")


def _add_paths(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        type=Path,
        metavar="PATH",
        help="robot directory or robot.yaml (default: every robots/*/robot.yaml)",
    )


COMMANDS: dict[str, Callable[[Console, argparse.Namespace], int]] = {
    "validate": commands.validate,
    "kinematics": commands.kinematics,
    "generate": commands.generate,
    "check": commands.check,
    "new": commands.new,
    "import-params": commands.import_params,
    "import-hardware": commands.import_hardware,
    "schema": commands.schema_cmd,
}


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    con = Console(quiet=args.quiet, verbose=args.verbose, color=args.color)
    try:
        return COMMANDS[args.command](con, args)
    except (UsageError, OutputError) as exc:
        print(f"mulinex-gen: error: {exc}", file=sys.stderr)
        return commands.EXIT_USAGE
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # e.g. `mulinex-gen schema | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return commands.EXIT_OK
    except Exception as exc:  # a fault of the tool: never exit 1 (invalid, or drift)
        if os.environ.get("MULINEX_GEN_TRACEBACK"):
            raise
        print(internal_error(args.command, exc), file=sys.stderr)
        return commands.EXIT_INTERNAL


def internal_error(command: str, exc: BaseException) -> str:
    """What failed and where, in a few lines: not the user's description (whose problems are
    diagnostics), so neither exit 1 nor, for `check`, "out of date"."""
    frames = traceback.extract_tb(exc.__traceback__)
    where = next((f for f in reversed(frames) if "/generator/" in f.filename), None)
    at = f" at {Path(where.filename).name}:{where.lineno} ({where.name})" if where else ""
    return (f"mulinex-gen: internal error in `{command}`: {type(exc).__name__}: {exc}{at}\n"
            "This is a fault of mulinex-gen, not of your description; please report it with "
            "the command line, the description and this message (MULINEX_GEN_TRACEBACK=1 "
            "prints the traceback).")
