"""``zonetraj analyze MODEL [--alpha A] [--combine C] [--grid N] [--weights W] --out DIR``:
the elements' extrema and the zone, written to DIR/zone.json and DIR/figures/*.png."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from zonetraj._core.files import output_folder, save_png
from zonetraj.cli.args import add_model, finite_float, robot_of
from zonetraj.errors import InputError
from zonetraj.zones import COMBINATIONS, DEFAULT_ALPHA, DEFAULT_COMBINE, DEFAULT_GRID, ZoneAnalysis, analyze

UNSELECTIVE_FRACTION = 0.95  # a zone this large is worth a note: it hardly constrains a path
# The note's examples, as measured on skew5 (docs/zones.md): its union covers 99.65 % at α = 0.1
# and 50 % at a tenth of it; the mean score at α = 0.3 covers 20 %.
SMALLER_ALPHA_FACTOR = 0.1
SCORE_EXAMPLE_ALPHA = 0.3


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_model(parser)
    parser.add_argument("--alpha", type=finite_float, default=DEFAULT_ALPHA,
                        help=f"zone level in (0, 1]: normalized modulus counted as near the minimum "
                             f"(default {DEFAULT_ALPHA})")
    parser.add_argument("--combine", choices=COMBINATIONS, default=DEFAULT_COMBINE,
                        help=f"how the elements' regions combine (default {DEFAULT_COMBINE})")
    parser.add_argument("--grid", type=int, default=DEFAULT_GRID,
                        help=f"grid points per zone joint (default {DEFAULT_GRID})")
    parser.add_argument("--weights", help="element weights for --combine score, e.g. m11=2,s21=1 (others 0)")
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


def summary(analysis: ZoneAnalysis) -> str:
    """The analysis's extrema table and zone fraction, with a note when the zone hardly selects."""
    lines = [analysis.summary()]
    zone = analysis.zone
    if zone.fraction >= UNSELECTIVE_FRACTION:
        tries = [f"a smaller level (e.g. --alpha {zone.alpha * SMALLER_ALPHA_FACTOR:g}, a tenth of {zone.alpha:g})"]
        if zone.combine != "score":
            tries.append(f"the elements' mean score (e.g. --combine score --alpha {SCORE_EXAMPLE_ALPHA:g})")
        lines.append(f"note: the zone covers almost the whole workspace, so it will hardly constrain a path; with "
                     f"{len(zone.terms)} elements try {' or '.join(tries)}")
    return "\n".join(lines)


def write_figures(analysis: ZoneAnalysis, directory: Path) -> list[Path]:
    """The analysis's figures (:func:`zonetraj.zones.plots.analysis_figures`) as PNGs in ``directory``."""
    from zonetraj.zones.plots import analysis_figures  # matplotlib only when drawing

    return [save_png(figure, directory / name) for name, figure in analysis_figures(analysis).items()]


def handle(args: argparse.Namespace) -> int:
    robot = robot_of(args)
    weights = parse_weights(args.weights) if args.weights else None
    progress = lambda message: print(f"analyze: {message}", file=sys.stderr, flush=True)
    with output_folder(args.out, "--out", "zone.json") as out:
        analysis = analyze(robot, alpha=args.alpha, combine=args.combine, grid=args.grid, weights=weights,
                           progress=progress)
        analysis.to_json(out / "zone.json")
        if not args.no_figures:
            progress("figures")
            write_figures(analysis, out / "figures")
    print(summary(analysis))
    print(f"wrote {args.out / 'zone.json'}" + ("" if args.no_figures else f" and {args.out / 'figures'}/"))
    return 0
