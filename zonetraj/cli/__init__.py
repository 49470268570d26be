"""The ``zonetraj`` command: one subcommand per module of this package (``run``, ``info``,
``make-model``, ``analyze``, ``plan``, ``check``, ``replay``), each with ``register(subparsers)`` that adds
its parser and sets ``handler`` to a function ``(args) -> int``.

User errors (:class:`ZonetrajError`) print one line and exit with status 2, Ctrl-C one line
and status 130 (128 + SIGINT, as shells report it); nothing else is caught, so bugs keep
their traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import sys
from collections.abc import Iterator

from zonetraj.cli import analyze, check, info, make_model, plan, replay, run
from zonetraj.errors import ZonetrajError

COMMANDS = [run, info, make_model, analyze, plan, check, replay]


def build_parser() -> argparse.ArgumentParser:
    """The ``zonetraj`` parser with every subcommand."""
    parser = argparse.ArgumentParser(prog="zonetraj", description="motion laws for manipulators, planned inside the "
                                     "zones of their inertia parameters (Krakhmalev & Petreshin 2014)")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.register(subparsers)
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


def main(argv: list[str] | None = None) -> int:
    """Run the command line ``argv`` (default: the process's); returns the exit status."""
    args = build_parser().parse_args(argv)
    with _library_notices_on_stderr():
        try:
            return args.handler(args) or 0
        except ZonetrajError as exc:
            print(f"zonetraj: error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("zonetraj: interrupted", file=sys.stderr)
            return 130
