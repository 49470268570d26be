"""``zonetraj run [MODEL]``: the main job on an arm (default: the paper's rpr3).

For now it reports the dynamic model; the zone analysis, planning and motion laws join it as
they land.
"""

from __future__ import annotations

import argparse

from zonetraj.commands.info import describe
from zonetraj.robot import load_robot


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("run", help="run the whole pipeline on an arm (default: rpr3)")
    parser.add_argument("model", nargs="?", default="rpr3", help="MJCF file or built-in name (default: rpr3)")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    robot = load_robot(args.model)
    print(describe(robot, robot.bounds.mean(axis=1)))
    return 0
