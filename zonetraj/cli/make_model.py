"""``zonetraj make-model rpr3 [--l3 L] [--m3 M] … --out FILE``: the paper's arm with other parameters."""

from __future__ import annotations

import argparse
from dataclasses import fields
from pathlib import Path

from zonetraj._core.files import atomic_path, check_output_file
from zonetraj.cli.args import finite_float
from zonetraj.model import RPR3Parameters, load_robot, rpr3_mjcf


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    parser.add_argument("arm", choices=["rpr3"], help="the arm family")
    for field in fields(RPR3Parameters):
        parser.add_argument(f"--{field.name}", type=finite_float, default=field.default,
                            help=f"(default {field.default}; SI units)")
    parser.add_argument("--payload", type=finite_float, dest="m3", help="alias of --m3: the point mass at the tip, kg")
    parser.add_argument("--out", required=True, type=Path, help="MJCF file to write")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    check_output_file(args.out, "--out")
    params = RPR3Parameters(**{f.name: getattr(args, f.name) for f in fields(RPR3Parameters)})
    with atomic_path(args.out) as tmp:  # renamed onto --out only once it loads
        tmp.write_text(rpr3_mjcf(params), encoding="utf-8")
        robot = load_robot(tmp)
    print(f"wrote {args.out} ({robot.n} joints, sha256 {robot.model_hash[:12]})")
    return 0
