"""``zonetraj analyze MODEL [--alpha A | --share S] [--combine C] [--elements E] [--measure M,…] [--grid N]
[--weights W] --out DIR``: the elements' extrema, the inertia measures and the zone, written to
DIR/zone.json and DIR/figures/*.png."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from zonetraj._core.files import output_folder
from zonetraj.cli.args import add_model, finite_float, robot_of
from zonetraj.errors import InputError
from zonetraj.zones import (
    AUTO_SHARE,
    COMBINATIONS,
    DEFAULT_ALPHA,
    DEFAULT_COMBINE,
    DEFAULT_GRID,
    SELECTIONS,
    ZONE_MEASURES,
    ZoneOptions,
    analyze,
)
from zonetraj.zones.outputs import FIGURES, ZONE_FILE, write_analysis


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_model(parser)
    level = parser.add_mutually_exclusive_group()
    level.add_argument("--alpha", type=finite_float,
                       help=f"zone level in (0, 1]: normalized modulus counted as near the minimum "
                            f"(default {DEFAULT_ALPHA})")
    level.add_argument("--share", type=finite_float,
                       help=f"the zone's share of the workspace in (0, 1) instead of a level (e.g. {AUTO_SHARE})")
    parser.add_argument("--combine", choices=COMBINATIONS,
                        help=f"how the terms' regions combine (default {DEFAULT_COMBINE})")
    parser.add_argument("--elements", choices=SELECTIONS, default="auto",
                        help="the elements that make the zone: all varying ones (the paper), M's diagonal, or auto "
                             "(default: the paper's where it covers at most 60%% of the workspace, else M's "
                             "diagonal's mean score for a 30%% share)")
    parser.add_argument("--measure", type=lambda text: [m for m in text.replace(" ", "").split(",") if m],
                        metavar="NAME[,NAME]",
                        help=f"build the zone on inertia measures instead of elements: {', '.join(ZONE_MEASURES)}")
    parser.add_argument("--tool", help="site or body the tool measures use (default: the site 'tool', else the "
                                       "last link)")
    parser.add_argument("--grid", type=int, default=DEFAULT_GRID,
                        help=f"grid points per zone joint (default {DEFAULT_GRID})")
    parser.add_argument("--weights", help="term weights for --combine score, e.g. m11=2,s21=1 (others 0)")
    parser.add_argument("--no-figures", action="store_true", help="write zone.json only")
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    parser.set_defaults(handler=handle)
def parse_weights(text: str) -> dict[str, float]:
    """'m11=2,s21=1' → {'m11': 2.0, 's21': 1.0}; InputError if malformed."""
    weights: dict[str, float] = {}
    for item in filter(None, text.replace(" ", "").split(",")):
        name, sep, value = item.partition("=")
        try:
            weights[name] = finite_float(value)
        except argparse.ArgumentTypeError:
            sep = ""
        if not sep or not name:
            raise InputError(f"--weights item {item!r} is not NAME=NUMBER (e.g. m11=2,s21=1)")
    return weights


def handle(args: argparse.Namespace) -> int:
    robot = robot_of(args)
    weights = parse_weights(args.weights) if args.weights else None
    progress = lambda message: print(f"analyze: {message}", file=sys.stderr, flush=True)
    with output_folder(args.out, "--out", ZONE_FILE) as out:
        options = ZoneOptions(alpha=args.alpha, share=args.share, combine=args.combine, elements=args.elements,
                              measures=args.measure or (), weights=weights, grid=args.grid, report_measures=True,
                              tool=args.tool)
        analysis = analyze(robot, options, progress=progress)
        write_analysis(analysis, out, figures=not args.no_figures, progress=progress)
    print(analysis.summary())
    print(f"wrote {args.out / ZONE_FILE}" + ("" if args.no_figures else f" and {args.out / FIGURES}/"))
    return 0
