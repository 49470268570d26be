"""``zonetraj check MODEL law.csv [--meta law.json] [--zone zone.json] [--plot law.png]
[--velocity-limit V] [--acceleration-limit A] [--effort-limit E]``: validate a motion law file
against the arm, its limits (the model's, or those given; never the sidecar's, whose differing
limits are a warning) and a zone.

Exit status: 0 when every check passes, 1 when one fails (the report says which, where), 2 for
unreadable input.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from zonetraj._core.files import check_output_file
from zonetraj.cli.args import LIMIT_KINDS, add_law_arguments, add_limits, limits_of, robot_of
from zonetraj.laws import load_law
from zonetraj.laws.checks import limit_differences
from zonetraj.laws.outputs import write_law_figure
from zonetraj.zones import load_zone


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_law_arguments(parser)
    parser.add_argument("--zone", type=Path, help="zone.json from `zonetraj analyze`: check every sample is inside")
    parser.add_argument("--plot", type=Path, help="also draw the law (q, q̇, q̈, τ with limits) to this PNG")
    add_limits(parser, "to check against")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    if args.plot is not None:
        check_output_file(args.plot, "--plot")
    robot = robot_of(args)
    law = load_law(args.law, args.meta)
    zone = load_zone(args.zone) if args.zone is not None else None
    # The limits are the model's (or the user's), never the file's under test: a sidecar
    # claiming wide limits must not let a law that breaks the arm's pass.
    limits = limits_of(args, robot)
    given = [f"--{kind}-limit" for kind in LIMIT_KINDS if getattr(args, f"{kind}_limit") is not None]
    source = f"the model's, with {', '.join(given)}" if given else "the model's"
    report = law.check(robot, limits, zone)
    print(f"{law.method} law, {law.n} joints, {law.t.size} samples, duration {law.duration_s:.4f} s, "
          f"limits {source}")
    differences = [] if law.limits is None else limit_differences(law.limits, limits, robot.joint_names)
    if differences:
        print(f"warning: the sidecar's limits differ from {source} ({'; '.join(differences)}): checked against "
              f"{source}")
    if zone is None and law.zone is not None:
        print(f"note: the law was made for a zone ({law.zone}); pass --zone zone.json to check membership")
    print(report.summary())
    if args.plot is not None:
        print(f"wrote {write_law_figure(law, robot, args.plot, limits)}")
    print("all checks passed" if report.ok else f"{len(report.failures())} check(s) failed")
    return 0 if report.ok else 1
