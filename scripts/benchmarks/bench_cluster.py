"""`zonetraj study` at scale on rpr3: throughput in motions per minute with 1 and 2 Dask workers,
Dask's per-task overhead against calling the task function directly (in-process, --workers 0),
and the time to resume a study whose tasks have all finished.

    python scripts/benchmarks/bench_cluster.py [--motions N] [--intervals N] [--resume-tasks N]

Each run writes into a fresh temporary folder; the compile cache is ZONETRAJ_CACHE_DIR's.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from zonetraj.batch.runner import run_batch
from zonetraj.batch.spec import read_study

STUDY = """
[study]
modes = ["inside", "outside"]
timings = ["nlp", "toppra"]
[arm]
model = "{model}"
[variants]
grid = {{ alpha = [0.1, 0.15] }}
[motions]
kind = "random"
count = {motions}
[planner]
intervals = {intervals}
"""


def _timed(study, workers: int) -> tuple[float, int]:
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        run = run_batch(study, Path(folder) / "out", workers=workers)
        return time.perf_counter() - started, run.executed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--motions", type=int, default=6)
    parser.add_argument("--intervals", type=int, default=20)
    parser.add_argument("--resume-tasks", type=int, default=1000)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "s.toml"
        path.write_text(STUDY.format(model="rpr3", motions=args.motions, intervals=args.intervals))
        study = read_study(path)
        motions = len(study.variants) * args.motions
        here, tasks = _timed(study, 0)
        one, _ = _timed(study, 1)
        two, _ = _timed(study, 2)
        print(f"rpr3: {len(study.variants)} variants × {args.motions} motions × {len(study.modes)} modes = {tasks} "
              f"tasks, {args.intervals} intervals")
        print("| run | wall s | motions/min | vs in-process |")
        print("|---|---|---|---|")
        for name, seconds in (("in process (--workers 0)", here), ("1 Dask worker", one), ("2 Dask workers", two)):
            print(f"| {name} | {seconds:.1f} | {60 * motions / seconds:.1f} | {here / seconds:.2f}× |")
        print(f"2 workers / 1 worker: {one / two:.2f}×; Dask overhead per task with 1 worker (cluster start "
              f"included): {100 * (one - here) / here:+.1f} %")
        # Resume: a study of --resume-tasks tasks whose results are all stored.
        count = max(1, args.resume_tasks // (2 * len(study.modes)))
        path.write_text(STUDY.format(model="rpr3", motions=count, intervals=4))
        big = read_study(path)
        out = Path(folder) / "resume"
        run_batch(big, out, workers=2)
        started = time.perf_counter()
        run = run_batch(big, out, workers=2)
        print(f"resume of {run.reused} stored tasks: {time.perf_counter() - started:.2f} s "
              f"({run.executed} run again)")


if __name__ == "__main__":
    main()
