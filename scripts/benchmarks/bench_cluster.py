"""`zonetraj study` at scale: throughput in motions per minute with 1 and 2 Dask workers on rpr3
and chain7, Dask's per-task overhead against calling the task function directly, and the time to
resume a study whose tasks have all finished.

    python scripts/benchmarks/bench_cluster.py [--motions N] [--chain7-motions N] [--resume-tasks N]

Each configuration runs the same study twice into fresh folders and times the second run: the
first loads the models and zones into the workers' processes (as a long study does once) and
fills the compile cache, so the second measures the steady state a long study runs in. The
LocalCluster is started before the clock (its start-up, ~2 s, is paid once per study, not per
task). Baseline of the same run: the tasks called directly in this process (``--workers 0``),
with one BLAS/OpenMP thread as Dask's workers have.
Targets (the cluster issue): 2 workers ≥ 1.8× one worker; Dask's overhead ≤ 5 % per task;
resuming 1,000 finished tasks ≤ 2 s. Needs ``pip install "zonetraj[cluster]"``.
"""

from __future__ import annotations

import os

# Dask's workers run with one BLAS/OpenMP thread each (distributed's pre-spawn environment); the
# direct baseline must too, or it borrows the second core and inflates the overhead. Set before
# numpy, CasADi and IPOPT load their libraries.
for _variable in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ[_variable] = "1"

import argparse  # noqa: E402 — after the thread settings
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from dask.distributed import LocalCluster  # noqa: E402

from zonetraj.batch import read_study, run_batch  # noqa: E402

STUDY = """
[study]
modes = {modes}
timings = {timings}
[arm]
model = "{model}"
[variants]
grid = {{ effort_scale = [1.0, 0.8] }}
[motions]
kind = "random"
count = {motions}
[planner]
intervals = {intervals}
"""


def _study(folder: Path, name: str, **fields):
    path = folder / f"{name}.toml"
    path.write_text(STUDY.format(**fields))
    return read_study(path)


def _steady_seconds(study, folder: Path, **where) -> tuple[float, int]:
    """Wall time of the second of two runs of ``study`` into fresh folders, and its task count."""
    run_batch(study, folder / f"warm-{len(list(folder.iterdir()))}", **where)
    started = time.perf_counter()
    run = run_batch(study, folder / f"timed-{len(list(folder.iterdir()))}", **where)
    return time.perf_counter() - started, run.executed


def _throughput(model: str, motions: int, intervals: int, folder: Path) -> None:
    study = _study(folder, model, model=model, motions=motions, intervals=intervals,
                   modes='["inside", "outside"]', timings='["nlp", "toppra"]')
    count = len(study.variants) * motions
    here, tasks = _steady_seconds(study, folder, workers=0)
    times = {"in process (direct calls)": here}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            times[f"{workers} Dask worker{'s' * (workers > 1)}"] = _steady_seconds(
                study, folder, scheduler=cluster.scheduler_address)[0]
    print(f"\n{model}: {len(study.variants)} variants × {motions} motions × {len(study.modes)} modes = {tasks} tasks "
          f"({intervals} intervals)")
    print("| run | wall s | motions/min | vs direct |")
    print("|---|---|---|---|")
    for name, seconds in times.items():
        print(f"| {name} | {seconds:.1f} | {60 * count / seconds:.1f} | {here / seconds:.2f}× |")
    one, two = times["1 Dask worker"], times["2 Dask workers"]
    overhead = (one - here) / tasks
    print(f"2 workers / 1 worker: {one / two:.2f}× ({'PASS' if one / two >= 1.8 else 'MISS'}, target ≥ 1.8×); "
          f"Dask's overhead with 1 worker: {1000 * overhead:+.0f} ms per task, {100 * (one - here) / here:+.1f} % "
          f"({'PASS' if one - here <= 0.05 * here else 'MISS'}, target ≤ 5 %)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--motions", type=int, default=10, help="rpr3 motions per variant (default 10)")
    parser.add_argument("--chain7-motions", type=int, default=3, help="chain7 motions per variant (default 3)")
    parser.add_argument("--intervals", type=int, default=40)
    parser.add_argument("--resume-tasks", type=int, default=1000)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        _throughput("rpr3", args.motions, args.intervals, folder)
        if args.chain7_motions:
            _throughput("chain7", args.chain7_motions, args.intervals, folder)
        # Resume: a study of --resume-tasks cheap tasks (the naive mode, few intervals), all stored.
        per_variant = max(1, args.resume_tasks // 2)
        big = _study(folder, "resume", model="rpr3", motions=per_variant, intervals=4, modes='["naive"]',
                     timings='["nlp"]')
        out = folder / "resume-out"
        first = run_batch(big, out, workers=2)
        started = time.perf_counter()
        again = run_batch(big, out, workers=2)
        seconds = time.perf_counter() - started
        print(f"\nresume of {again.reused} stored tasks ({first.executed} run first): {seconds:.2f} s, "
              f"{again.executed} run again ({'PASS' if seconds <= 2.0 else 'MISS'}, target ≤ 2 s for "
              "1,000)")


if __name__ == "__main__":
    main()
