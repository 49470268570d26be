"""``zonetraj study STUDY.toml --out DIR [--workers K | --scheduler ADDRESS] [--retry-failed]``:
a study across arm variants (docs/batch.md), as tasks of one variant × motion × mode on a
Dask cluster, resumable.

DIR holds the task store (``tasks/``, ``attempts/``), each variant's model, zone and motions
(``variants/``), and ``study.csv``, ``summary.json``, ``figures/`` and ``report.html``. Run
again with the same command, it redoes only the tasks without a stored result. Exit status 1
when a task failed (its rows and the report say why), 2 for bad input.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from zonetraj._core.files import check_output_folder, write_atomically, write_bytes_atomically
from zonetraj.cli.args import integer_from
from zonetraj.errors import InputError

MARKER = "batch.json"  # what marks a folder as a batch study's, which a run may continue


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    parser.add_argument("study", type=Path, help="the study file (TOML; docs/batch.md)")
    parser.add_argument("--out", type=Path, required=True, help="the study's folder: new, or an earlier run's "
                                                                "to continue")
    parser.add_argument("--workers", type=integer_from(0),
                        help=f"worker processes of a local Dask cluster (default: the CPU count, {os.cpu_count()}); "
                             "0 runs every task in this process, without Dask")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="run on the Dask cluster of this scheduler (e.g. tcp://host:8786) instead; its workers "
                             "need this install and must see DIR and the model files at the same paths")
    parser.add_argument("--retry-failed", action="store_true", help="run the tasks whose stored result is a failure "
                                                                    "again (default: keep them)")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from zonetraj.batch.spec import read_study
    from zonetraj.model.loading import mujoco_can_open

    if args.scheduler is not None and args.workers is not None:
        raise InputError("give --workers or --scheduler, not both: a scheduler's cluster has its own workers")
    study = read_study(args.study)  # whole: every variant's model, payload, site and pairs, before any write
    out = check_output_folder(args.out, "--out", MARKER)
    if not mujoco_can_open(out.resolve()):
        raise InputError(f"--out {str(out)!r} is not UTF-8, which MuJoCo needs to open the variants' models "
                         "written there: give a folder whose path is UTF-8")
    workers = os.cpu_count() or 1 if args.workers is None else args.workers
    from zonetraj.batch.outputs import write_outputs
    from zonetraj.batch.runner import check_scheduler, run_batch

    if args.scheduler is not None:
        check_scheduler(args.scheduler)  # before anything is written
    out.mkdir(parents=True, exist_ok=True)
    write_atomically(out / MARKER, json.dumps({"format": "zonetraj.batch/1", "study": str(args.study.resolve())},
                                              indent=1) + "\n")
    write_bytes_atomically(out / "study.toml", args.study.read_bytes())  # what was run, for the record
    run = run_batch(study, out, workers=workers, scheduler=args.scheduler, retry_failed=args.retry_failed,
                    progress=True)
    for variant in write_outputs(study, run, out):
        print(f"{variant.name} ({', '.join(f'{k} = {v}' for k, v in variant.params.items())}):")
        for sentence in variant.verdict:
            print(f"- {sentence}")
    for name, reason in run.variant_failures.items():
        print(f"{name}: not prepared: {reason}")
    print(f"{len(run.tasks)} tasks: {run.executed} run now, {run.reused} done before, {run.failed} failed; wrote "
          f"{args.out}/: report.html, study.csv, summary.json, figures/, variants/, tasks/")
    return 1 if run.failed or run.variant_failures else 0

