"""The ``zonetraj`` command: one subcommand per module in ``zonetraj.commands``.

User errors (:class:`ZonetrajError`) print one line and exit with status 2; nothing else is
caught, so bugs keep their traceback.
"""

from __future__ import annotations

import argparse
import sys

from zonetraj.commands import COMMANDS
from zonetraj.errors import ZonetrajError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="zonetraj", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args) or 0
    except ZonetrajError as exc:
        print(f"zonetraj: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
