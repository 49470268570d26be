"""``zonetraj make-model rpr3 [--l3 L] [--m3 M] … --out FILE``: the paper's arm with other parameters."""

from __future__ import annotations

import argparse
from dataclasses import fields
from pathlib import Path

from zonetraj._core.files import write_atomically
from zonetraj.model import RPR3Parameters, load_robot, rpr3_mjcf


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("make-model", help="write the paper's RPR arm with other parameters as MJCF")
    parser.add_argument("arm", choices=["rpr3"], help="the arm family")
    for field in fields(RPR3Parameters):
        parser.add_argument(f"--{field.name}", type=float, default=field.default,
                            help=f"(default {field.default}; SI units)")
    parser.add_argument("--payload", type=float, dest="m3", help="alias of --m3: the point mass at the tip, kg")
    parser.add_argument("--out", required=True, type=Path, help="MJCF file to write")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    params = RPR3Parameters(**{f.name: getattr(args, f.name) for f in fields(RPR3Parameters)})
    write_atomically(args.out, rpr3_mjcf(params))
    robot = load_robot(args.out)  # proves the file compiles
    print(f"wrote {args.out} ({robot.n} joints, sha256 {robot.model_hash[:12]})")
    return 0
