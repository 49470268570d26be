"""``zonetraj cell CELL.toml --out DIR [--points N] [--span S] [--compare-modes] [--no-figures]``:
a cell's cycle under its takt time (docs/cells.md): each move's energy–time front, the takt
split three ways, the energy-optimal cycle as one law replayed in MuJoCo.

The cell file is checked whole, then the arm is mounted and the points resolved, before
anything is written; DIR is built in a staging folder and swapped in when the run ends
(``cell.json``, ``pareto.csv``, ``cycle.csv``, ``moves/``, ``replay/``, ``report.html``, …).
Exit status 1 when the replay fails its checks (tracking, saturation, not closing the cycle),
2 for bad input.
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from zonetraj.cli.args import integer_from, positive_float
from zonetraj.errors import InputError

MARKER = "cell.json"  # zonetraj.cells.outputs.MARKER: what marks DIR as a cell's output


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    parser.add_argument("cell", type=Path, help="the cell file (TOML; docs/cells.md)")
    parser.add_argument("--out", type=Path, required=True, help="the output folder (new, empty, or an earlier "
                                                                "cell run's, which is replaced)")
    parser.add_argument("--points", type=integer_from(2), default=8, help="energy-optimal points per move's front "
                                                                          "(default 8)")
    parser.add_argument("--span", type=positive_float, default=3.0, help="each front runs from its time-optimal "
                                                                         "duration T_min to SPAN·T_min (default 3)")
    parser.add_argument("--recheck", type=integer_from(0), default=1,
                        help="front points per move also solved cold (from the straight line), the lower energy "
                             "kept (default 1; 0 for none)")
    parser.add_argument("--compare-modes", action="store_true", help="plan the fronts and the energy-optimal split "
                                                                     "in the other mode too (inside ↔ free)")
    parser.add_argument("--no-figures", action="store_true", help="skip figures/, cycle.gif and report.html")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from zonetraj._core.files import check_output_folder, output_folder
    from zonetraj.cells.spec import read_cell

    spec = read_cell(args.cell)
    check_output_folder(args.out, "--out", MARKER)
    from zonetraj.cells.front import FIRST_POINT_LEAD

    if args.span <= 1 + FIRST_POINT_LEAD:
        raise InputError(f"--span {args.span:g} must exceed {1 + FIRST_POINT_LEAD:g}: a front runs from "
                         f"{1 + FIRST_POINT_LEAD:g}·T_min to SPAN·T_min")
    if args.recheck > args.points:
        raise InputError(f"--recheck {args.recheck} must be at most --points {args.points}: each re-check solves "
                         "one front point again")
    from tqdm import tqdm
    from tqdm.contrib.logging import logging_redirect_tqdm

    from zonetraj.cells.outputs import sentences, write_cell
    from zonetraj.cells.run import run_cell, step_count

    with output_folder(args.out, "--out", MARKER) as out:
        with (tqdm(total=step_count(spec, args.points, args.compare_modes), desc="cell", unit="step",
                   file=sys.stderr, dynamic_ncols=True) as bar,
              logging_redirect_tqdm(loggers=[logging.getLogger("zonetraj")])):
            def step(label: str) -> None:  # before each step: the bar counts the steps started
                bar.set_description_str(f"cell: {label}")
                bar.update(1)

            run = run_cell(spec, out, front_points=args.points, span=args.span, compare_modes=args.compare_modes,
                           step=step, recheck=args.recheck)
        summary = write_cell(run, out, figures=not args.no_figures)
    for sentence in sentences(summary):
        print(f"- {sentence}")
    print(f"wrote {args.out}/: cell.json, pareto.csv, cycle.csv, cycle.trajectory.yaml, moves/, replay/"
          + ("" if args.no_figures else ", figures/, report.html" + (", cycle.gif" if summary["figures"]["gif"][
              "written"] else "")))
    for failure in summary["replay"]["failures"]:
        print(f"zonetraj: {failure}", file=sys.stderr)
    return 1 if summary["replay"]["failures"] else 0
