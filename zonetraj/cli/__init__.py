"""The ``zonetraj`` command: one subcommand per module of this package (``run``, ``study``, ``info``,
``make-model``, ``analyze``, ``plan``, ``check``, ``replay``), each with ``configure(parser)`` that
adds its arguments and sets ``handler`` to a function ``(args) -> int``.

Only the module of the command being run is imported (it imports its pipeline stages), so
``zonetraj --help`` and argument errors do not wait for MuJoCo, CasADi, TOPPRA or matplotlib.
Exit statuses: 0 all done; 1 a solve, law, replay or check failed (a :class:`SolverError`, or a
command's own list of failures), one line each; 2 bad input only (:class:`InputError`,
:class:`ModelError`, argparse's errors), one line; Ctrl-C one line and status 130 (128 + SIGINT,
as shells report it). An OSError of the machine, not of the code (a full disk, a read-only or
forbidden place, too many open files: :data:`ENVIRONMENT_ERRORS`), is one line naming the file
and the error, status 1 (the run failed) or 2 (a place the user gave). Nothing else is caught,
so bugs (a missing file of zonetraj's own, a TypeError) keep their traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import importlib
import importlib.metadata
import io
import logging
import os
import sys
import tomllib
from collections.abc import Iterator
from pathlib import Path

from zonetraj.cli.args import Parser, join_negative_values
from zonetraj.errors import SolverError, ZonetrajError

# command → its one-line help (the module is zonetraj.cli.<command with _ for ->).
COMMANDS = {
    "run": "the study on an arm: zone, start/goal pairs planned in every mode, timed, replayed in MuJoCo, and the "
           "report (default arm: rpr3)",
    "study": "a study across arm variants from a STUDY.toml: every variant × motion × mode as a task on a Dask "
             "cluster, resumable, with a report across variants",
    "info": "print the arm's model summary and M, S, K, G at a configuration",
    "make-model": "write the paper's RPR arm with other parameters as MJCF",
    "analyze": "find the extrema of the elements of M, S, K and the zone they mark",
    "plan": "plan a rest-to-rest motion inside (or outside) the zone",
    "check": "validate a motion law (law.csv + law.json) against the arm, its limits and a zone",
    "replay": "replay a motion law in MuJoCo: its inverse dynamics at every sample, or a simulation that tracks it",
    "export": "write a motion law as ROS's JointTrajectory message (YAML or JSON) for a controller's tooling",
    "cell": "a cell's cycle under a takt time from a CELL.toml: energy-time fronts, the takt split, the cycle as "
            "one law replayed in MuJoCo",
    "layout": "where to put the arm: a cell's base placement searched by planned cycle energy, the zone as the "
              "cheap predictor",
}


# errno → (exit status, what to do): the OSErrors the CLI reports as one line.
_SPACE = "free some space or write elsewhere"
_PLACE = "give a place you may write"
ENVIRONMENT_ERRORS = {
    errno.ENOSPC: (1, _SPACE), errno.EDQUOT: (1, _SPACE), errno.EFBIG: (1, _SPACE),
    errno.EIO: (1, "check the device"), errno.EMFILE: (1, "raise the limit of open files (ulimit -n)"),
    errno.ENFILE: (1, "close other programs' files"),
    errno.EROFS: (2, _PLACE), errno.EACCES: (2, _PLACE), errno.EPERM: (2, _PLACE),
    errno.ENAMETOOLONG: (2, "give a shorter path"), errno.ELOOP: (2, "give a path without a loop of links"),
}


def _command_in(argv: list[str]) -> str | None:
    """The subcommand ``argv`` names (its first word that is not an option), if any."""
    return next((arg for arg in argv if not arg.startswith("-")), None)


def version() -> str:
    """``zonetraj X.Y.Z (PACKAGE DIR)``: the installed distribution's version, or, when zonetraj
    runs from a source tree that is not installed, the version its pyproject.toml declares."""
    package = Path(__file__).resolve().parents[1]
    try:
        number = importlib.metadata.version("zonetraj")
    except importlib.metadata.PackageNotFoundError:
        pyproject = package.parent / "pyproject.toml"
        try:
            number = f"{tomllib.loads(pyproject.read_text())['project']['version']} (source tree, not installed)"
        except (OSError, KeyError, tomllib.TOMLDecodeError):
            number = "unknown (not installed, no pyproject.toml)"
    return f"zonetraj {number} ({package})"


class _Version(argparse.Action):
    """--version: prints :func:`version` and exits 0; reads the metadata only when given (it
    costs ~20 ms, which every other command would pay)."""

    def __init__(self, option_strings: list[str], dest: str, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS,
                         help="print the installed version and the package's folder, and exit")

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        print(version())
        parser.exit()


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The ``zonetraj`` parser; ``command``'s subparser has its arguments (its module imported),
    the others only their help line. Default: every subparser complete."""
    parser = Parser(prog="zonetraj", description="motion laws for manipulators, planned inside the zones of their "
                                                 "inertia parameters (Krakhmalev & Petreshin 2014)")
    parser.add_argument("--version", action=_Version)
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, help_line in COMMANDS.items():
        subparser = subparsers.add_parser(name, help=help_line, description=help_line)
        if command is None or name == command:
            importlib.import_module(f"zonetraj.cli.{name.replace('-', '_')}").configure(subparser)
    return parser


@contextlib.contextmanager
def _library_notices_on_stderr() -> Iterator[None]:
    """zonetraj's log (compiling generated code, its fallbacks) on stderr, a line each, while
    a command runs."""
    logger, handler = logging.getLogger("zonetraj"), logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("zonetraj: %(message)s"))
    level = logger.level
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(level)


def _run(argv: list[str]) -> int:
    argv = join_negative_values(argv)
    command = _command_in(argv)
    args = build_parser(command if command in COMMANDS else "").parse_args(argv)
    with _library_notices_on_stderr():
        return args.handler(args) or 0


def main(argv: list[str] | None = None) -> int:
    """Run the command line ``argv`` (default: the process's); returns the exit status."""
    # A path that is not UTF-8 (its bytes read as lone surrogates) prints as its own bytes (on
    # stderr, backslashreplace: readably) under any locale, never an error after the work. Only
    # the process's own stdout: a caller's stream (a test's capture) keeps its settings.
    if sys.stdout is sys.__stdout__ and isinstance(sys.stdout, io.TextIOWrapper):
        sys.stdout.reconfigure(errors="surrogateescape")
    try:
        return _run(sys.argv[1:] if argv is None else list(argv))
    except ZonetrajError as exc:
        print(f"zonetraj: error: {exc}", file=sys.stderr)
        return 1 if isinstance(exc, SolverError) else 2
    except KeyboardInterrupt:
        print("zonetraj: interrupted", file=sys.stderr)
        return 130
    except OSError as exc:
        if exc.errno not in ENVIRONMENT_ERRORS:
            raise
        status, fix = ENVIRONMENT_ERRORS[exc.errno]
        names = " → ".join(str(name) for name in (exc.filename, exc.filename2) if name is not None)
        text = exc.strerror or os.strerror(exc.errno)
        print(f"zonetraj: error: {names or 'a file'}: {text} ({errno.errorcode[exc.errno]}): {fix}", file=sys.stderr)
        return status
