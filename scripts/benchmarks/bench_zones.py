"""Benchmark of the zone analysis, with baselines measured in the same run.

    python scripts/benchmarks/bench_zones.py [--grid 201] [--repeats 5] [--skew5]

(a) `analyze` on rpr3 end to end at grid N×N (default 201×201), cold: a fresh process with an
    empty compile cache, so import, symbolic build, C compilation, extrema and the zone are all
    included (target ≤ 2 s on one core); then warm (compile cache filled) in a fresh process.
(b) the zone's grid evaluation per point (compiled element values + normalization + union)
    versus a plain numpy evaluation of the paper's closed forms with the same normalization and
    union — the ratio is printed.
(c) with --skew5: `analyze` on the 5-joint skew5, cold and warm (no target; for the record).
Every process is pinned to one core.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import timeit

import numpy as np

CHILD = """
import os, sys, time
os.sched_setaffinity(0, {{0}})
start = time.perf_counter()
from zonetraj.model import load_robot
from zonetraj.zones import ZoneOptions, analyze
analysis = analyze(load_robot({model!r}), ZoneOptions(grid={grid}))
print(time.perf_counter() - start, analysis.zone.fraction)
"""


def timed_analyze(model: str, grid: int, cache: str) -> tuple[float, float]:
    """(seconds inside the child from its first import to the end, the zone fraction)."""
    env = dict(os.environ, ZONETRAJ_CACHE_DIR=cache, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    done = subprocess.run([sys.executable, "-c", CHILD.format(model=model, grid=grid)], env=env, check=True,
                          capture_output=True, text=True)
    seconds, fraction = done.stdout.split()
    return float(seconds), float(fraction)


def grid_evaluation(grid: int, repeats: int) -> None:
    from zonetraj.model import RPR3Parameters, load_robot
    from zonetraj.model.paper import PRINTED_ELEMENTS
    from zonetraj.zones import ZoneOptions, analyze

    robot = load_robot("rpr3")
    zone = analyze(robot, ZoneOptions(grid=grid)).zone
    q = np.tile(robot.bounds.mean(axis=1), (zone.grid.mask.size, 1))
    q[:, zone.joints] = zone.grid.points()
    forms = {e.name: e.corrected or e.printed for e in PRINTED_ELEMENTS}
    closed = [forms[t.name] for t in zone.terms]
    low = np.array([t.abs_min for t in zone.terms])
    span = np.array([t.abs_max - t.abs_min for t in zone.terms])
    params = RPR3Parameters()

    def numpy_union() -> np.ndarray:
        values = np.stack([f(q[:, 1], q[:, 2], params) for f in closed], axis=1)
        return ((np.abs(values) - low) / span).min(axis=1) <= zone.alpha

    assert np.array_equal(numpy_union(), zone.contains(q))  # same set, or the timing means nothing
    compiled_s = min(timeit.repeat(lambda: zone.contains(q), number=1, repeat=repeats))
    numpy_s = min(timeit.repeat(numpy_union, number=1, repeat=repeats))
    points = len(q)
    print(f"(b) zone membership on the {grid}×{grid} grid ({points} points, {len(closed)} elements):")
    print(f"    compiled (zonetraj)      {1e9 * compiled_s / points:8.1f} ns/point")
    print(f"    numpy closed forms       {1e9 * numpy_s / points:8.1f} ns/point")
    print(f"    ratio compiled / numpy   {compiled_s / numpy_s:8.2f}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=201)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--skew5", action="store_true", help="also time the 5-joint skew5 (about 1–2 min cold)")
    args = parser.parse_args(argv)
    models = [("rpr3", "rpr3")] + ([("skew5", "skew5")] if args.skew5 else [])
    for label, model in models:
        with tempfile.TemporaryDirectory() as cache:
            cold, fraction = timed_analyze(model, args.grid, cache)
            warm = min(timed_analyze(model, args.grid, cache)[0] for _ in range(3))
        target = " (target ≤ 2 s)" if label == "rpr3" else ""
        print(f"(a) analyze {label} at grid {args.grid}: cold {cold:.2f} s{target}, warm {warm:.2f} s; "
              f"union zone {100 * fraction:.1f}% of the workspace")
    grid_evaluation(args.grid, args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
