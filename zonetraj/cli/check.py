"""``zonetraj check MODEL law.csv [--meta law.json] [--zone zone.json] [--plot law.png]``:
validate a motion law file against the arm, its limits and a zone.

Exit status: 0 when every check passes, 1 when one fails (the report says which, where), 2 for
unreadable input.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from zonetraj._core.files import check_output_file
from zonetraj.cli.args import add_law_arguments, robot_of
from zonetraj.laws import load_law
from zonetraj.laws.outputs import write_law_figure
from zonetraj.model import Limits
from zonetraj.zones import load_zone


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_law_arguments(parser)
    parser.add_argument("--zone", type=Path, help="zone.json from `zonetraj analyze`: check every sample is inside")
    parser.add_argument("--plot", type=Path, help="also draw the law (q, q̇, q̈, τ with limits) to this PNG")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    if args.plot is not None:
        check_output_file(args.plot, "--plot")
    robot = robot_of(args)
    law = load_law(args.law, args.meta)
    zone = load_zone(args.zone) if args.zone is not None else None
    limits = law.limits if law.limits is not None else Limits.for_robot(robot)
    report = law.check(robot, limits, zone)
    print(f"{law.method} law, {law.n} joints, {law.t.size} samples, duration {law.duration_s:.4f} s, "
          f"limits from {'the sidecar' if law.limits is not None else 'the model defaults'}")
    if zone is None and law.zone is not None:
        print(f"note: the law was made for a zone ({law.zone}); pass --zone zone.json to check membership")
    print(report.summary())
    if args.plot is not None:
        print(f"wrote {write_law_figure(law, robot, args.plot, limits)}")
    print("all checks passed" if report.ok else f"{len(report.failures())} check(s) failed")
    return 0 if report.ok else 1
