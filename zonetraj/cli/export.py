"""``zonetraj export law.csv --out FILE.yaml|FILE.json [--format joint-trajectory] [--dt S] [--meta law.json]``:
write a motion law as ROS's JointTrajectory message (YAML or JSON by FILE's extension), for a
controller's tooling; no ROS needed (:mod:`zonetraj.laws.export`, written by :mod:`zonetraj.laws.outputs`).

Exit status: 0 when written, 2 for bad input (nothing written then).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from zonetraj._core.files import check_output_file
from zonetraj.cli.args import positive_float
from zonetraj.laws import load_law
from zonetraj.laws.export import DT_RANGE_S, FORMATS, placeholder_joint_names
from zonetraj.laws.outputs import EXTENSIONS, check_export_path, write_joint_trajectory


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    parser.add_argument("law", type=Path, help="the law's CSV (from `zonetraj plan` or `zonetraj run`)")
    parser.add_argument("--meta", type=Path, help="its JSON sidecar (default: the CSV's name with .json)")
    parser.add_argument("--format", choices=FORMATS, default=FORMATS[0],
                        help="joint-trajectory: ROS's trajectory_msgs/JointTrajectory (default)")
    parser.add_argument("--out", type=Path, required=True,
                        help=f"the file to write; its extension picks the encoding ({', '.join(EXTENSIONS)})")
    parser.add_argument("--dt", type=positive_float, metavar="S",
                        help=f"resample the law every S seconds, a controller's period in [{DT_RANGE_S[0]:g}, "
                             f"{DT_RANGE_S[1]:g}] (default: the law's own samples)")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    check_output_file(args.out, "--out")
    check_export_path(args.out, "--out")
    law = load_law(args.law, args.meta)
    path = write_joint_trajectory(law, args.out, args.dt)
    if law.joint_names is None:
        names = placeholder_joint_names(law.n)
        print(f"note: {args.law} names no joints (a version-1 file): exported as {names[0]}..{names[-1]}")
    points = "its samples" if args.dt is None else f"every {args.dt:g} s"
    print(f"wrote {path}: {law.method} law, {law.n} joints, {law.duration_s:.4f} s, {points}")
    return 0
