"""``zonetraj layout CELL.toml --out DIR [--workers K | --scheduler ADDRESS] [--no-figures]``:
where to put the arm (docs/layout.md).

The cell file and its ``[layout]`` are checked whole before any work; the candidates of the
placement region are assessed (reachability, the zone and inertia predictors) and the reachable
ones ranked (the cell's cycle at its takt, every move at one speed factor and energy-optimal),
the grid first, then a local refinement within the budget; the ranking's top few and the given
placement then get the full cell run (energy-optimal split). DIR is built in a staging folder
and swapped in when the run ends (``layout.csv``, ``layout.json``, ``best_cell.toml``,
``best_cell/``, ``figures/``, ``report.html``); each candidate's plan is a task stored in
``DIR.tasks/`` beside it, so a killed run resumes. Exit status 2 for bad input.
"""

from __future__ import annotations

import argparse
import logging
import sys
import time
from pathlib import Path

from zonetraj.cli.args import integer_from
from zonetraj.errors import InputError

MARKER = "layout.json"  # zonetraj.layout.outputs.MARKER: what marks DIR as a layout's output


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    parser.add_argument("cell", type=Path, help="the cell file with a [layout] table (TOML; docs/layout.md)")
    parser.add_argument("--out", type=Path, required=True, help="the output folder (new, empty, or an earlier "
                                                                "layout run's, which is replaced)")
    parser.add_argument("--workers", type=integer_from(0), default=0,
                        help="plan the candidates on a local Dask cluster of K worker processes (default 0: here)")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="plan them on the Dask cluster of this scheduler "
                                                                "(e.g. tcp://host:8786) instead")
    parser.add_argument("--no-figures", action="store_true", help="skip figures/ and report.html")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from zonetraj._core.files import check_output_folder, output_folder
    from zonetraj.layout.spec import read_layout

    if args.scheduler is not None and args.workers:
        raise InputError("give --workers or --scheduler, not both: a scheduler's cluster has its own workers")
    from zonetraj.layout.outputs import check_best_cell

    layout = read_layout(args.cell)
    check_best_cell(layout)
    check_output_folder(args.out, "--out", MARKER)
    from tqdm import tqdm
    from tqdm.contrib.logging import logging_redirect_tqdm

    from zonetraj.layout.candidates import reference_mounting
    from zonetraj.layout.outputs import sentences, write_layout
    from zonetraj.layout.search import confirm_top, search_layout
    from zonetraj.layout.workers import task_evaluator
    from zonetraj.model.mounting import mounted_robot

    with output_folder(args.out, "--out", MARKER) as out:
        started = time.process_time()
        mounted_robot(layout.cell.model, reference_mounting(layout.cell.mounting), out / "model.xml")
        with (tqdm(desc="layout", unit="step", file=sys.stderr, dynamic_ncols=True) as bar,
              logging_redirect_tqdm(loggers=[logging.getLogger("zonetraj")])):
            def step(label: str) -> None:
                bar.set_description_str(f"layout: {label}")
                bar.update(1)

            with task_evaluator(layout, args.out, workers=args.workers, scheduler=args.scheduler,
                                figures=not args.no_figures, step=step) as evaluate:
                rows = search_layout(layout, evaluate.rank)
                confirm_top(layout, rows, evaluate.confirm)
        summary = write_layout(layout, rows, out, figures=not args.no_figures,
                               cpu_time_s={"this_process": time.process_time() - started,
                                           "tasks": sum(r.get("task_cpu_s", 0.0) for r in rows),
                                           "full_runs": sum(r["confirm_cpu_s"] or 0.0 for r in rows)})
    for sentence in sentences(summary):
        print(f"- {sentence}")
    print(f"wrote {args.out}/: layout.csv, layout.json" + (", best_cell.toml" if summary["placements"]["best"] else "")
          + (", best_cell/" if (args.out / "best_cell").is_dir() else "")
          + ("" if args.no_figures else ", figures/heatmaps.png, report.html"))
    return 0

