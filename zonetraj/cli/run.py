"""``zonetraj run [MODEL] [--out DIR] …``: the whole pipeline on an arm (default: the paper's rpr3).

1. the zone analysis → DIR/zone.json, DIR/figures/;
2. start and goal (given, or the 25% and 75% points of the joint ranges moved into the zone);
3. the comparison study: energy-optimal plans inside, free of and outside the zone, and the
   naive straight line, at one duration, each retimed into a motion law → DIR/MODE/;
4. DIR/comparison.json and DIR/comparison.png, and the table on stdout.

Exit status 1 when a mode of the study failed (its solver status is in the table and the JSON).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from zonetraj.cli.analyze import summary, write_figures
from zonetraj.cli.args import add_ruckig_tolerance, add_transcription, parse_configuration, transcription_of
from zonetraj.laws import TIMINGS
from zonetraj.model import load_robot
from zonetraj.study import compare_modes, default_endpoints
from zonetraj.zones import COMBINATIONS, DEFAULT_ALPHA, DEFAULT_COMBINE, DEFAULT_GRID, analyze


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("run", help="the whole pipeline on an arm: zone, plans by mode, motion laws, "
                                               "comparison (default arm: rpr3)")
    parser.add_argument("model", nargs="?", default="rpr3", help="MJCF file or built-in name (default: rpr3)")
    parser.add_argument("--out", type=Path, default=Path("zonetraj-run"), help="output directory (default: zonetraj-run)")
    parser.add_argument("--alpha", type=float, default=DEFAULT_ALPHA, help=f"zone level (default {DEFAULT_ALPHA})")
    parser.add_argument("--combine", choices=COMBINATIONS, default=DEFAULT_COMBINE,
                        help=f"how the elements' regions combine (default {DEFAULT_COMBINE})")
    parser.add_argument("--grid", type=int, default=DEFAULT_GRID, help=f"zone grid points per joint (default {DEFAULT_GRID})")
    parser.add_argument("--start", help="start configuration q1,…,qn (default: 25%% of each range, moved into the zone)")
    parser.add_argument("--goal", help="goal configuration q1,…,qn (default: 75%% of each range, moved into the zone)")
    parser.add_argument("--duration", type=float, help="the plans' common duration T, s (default: 2× the straight "
                                                       "line's shortest feasible T)")
    add_transcription(parser)
    parser.add_argument("--timing", choices=TIMINGS, default="toppra", help="motion-law method (default toppra)")
    add_ruckig_tolerance(parser)
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from zonetraj.study.outputs import write_comparison  # matplotlib only when drawing

    def progress(message: str) -> None:
        print(f"run: {message}", file=sys.stderr, flush=True)

    robot = load_robot(args.model)
    start = parse_configuration(args.start, robot, "--start") if args.start else None
    goal = parse_configuration(args.goal, robot, "--goal") if args.goal else None
    transcription = transcription_of(args)
    analysis = analyze(robot, alpha=args.alpha, combine=args.combine, grid=args.grid, progress=progress)
    analysis.to_json(args.out / "zone.json")
    progress("zone figures")
    write_figures(analysis, args.out / "figures")
    print(summary(analysis))
    zone = analysis.zone
    if start is None or goal is None:
        default_start, default_goal = default_endpoints(robot, zone)
        start = default_start if start is None else start
        goal = default_goal if goal is None else goal
    print(f"start {start.round(4).tolist()} → goal {goal.round(4).tolist()}")
    comparison = compare_modes(robot, zone, start, goal, duration_s=args.duration, timing=args.timing,
                               transcription=transcription, progress=progress, ruckig_tolerance=args.ruckig_tolerance)
    write_comparison(comparison, args.out, progress)
    print(comparison.table())
    planned = [f"{r.mode}/" for r in comparison.results if r.plan is not None]
    print(f"wrote {args.out}/: " + ", ".join(["zone.json", "figures/", *planned]) + " comparison.json, comparison.png")
    return 1 if comparison.failures else 0
