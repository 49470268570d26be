"""The ``zonetraj`` command: one subcommand per module in ``zonetraj.commands``.

User errors (:class:`ZonetrajError`) print one line and exit with status 2; nothing else is
caught, so bugs keep their traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import sys
from collections.abc import Iterator

from zonetraj.commands import COMMANDS
from zonetraj.errors import ZonetrajError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="zonetraj", description=__doc__.splitlines()[0])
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
    args = build_parser().parse_args(argv)
    with _library_notices_on_stderr():
        try:
            return args.handler(args) or 0
        except ZonetrajError as exc:
            print(f"zonetraj: error: {exc}", file=sys.stderr)
            return 2


if __name__ == "__main__":
    sys.exit(main())
