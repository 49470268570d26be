"""The objective of each planning mode side by side, for two representative rpr3 start/goal pairs.

    python scripts/examples/compare_modes.py [--intervals 50] [--duration 2]

For each pair and each of the objectives energy and effort (fixed duration), prints every
mode's objective value, its energy ∫Σ|τq̇|dt on the dense samples, and the fraction of the
time spent inside the zone; then the minimum time of each optimized mode.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from zonetraj import SolverError, analyze, load_robot, plan
from zonetraj.planning import TranscriptionOptions

PAIRS = {
    "A: (0.5, 0.3, 0) -> (2.5, -0.22, 1.5)": (np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])),
    "B: (0, -0.2, -1) -> (3, -0.2, 1)": (np.array([0.0, -0.2, -1.0]), np.array([3.0, -0.2, 1.0])),
}
MODES = ("naive", "free", "inside", "outside")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--intervals", type=int, default=50)
    parser.add_argument("--duration", type=float, default=2.0)
    args = parser.parse_args()
    robot = load_robot("rpr3")
    transcription = TranscriptionOptions(intervals=args.intervals)
    zone = analyze(robot).zone
    for name, (start, goal) in PAIRS.items():
        print(f"pair {name}, T = {args.duration:g} s, N = {args.intervals}")
        print(f"  {'objective':<12}" + "".join(f"{mode:>24}" for mode in MODES))
        for objective in ("energy", "effort"):
            cells = []
            for mode in MODES:
                print(f"compare: {name[0]} {objective} {mode}", file=sys.stderr, flush=True)
                result = plan(robot, start, goal, zone=zone, mode=mode, objective=objective,
                              duration_s=args.duration, transcription=transcription)
                cells.append(f"{result.objective_value:9.4f} ({result.energy_J:6.3f} J, {result.zone_time_fraction:4.0%})")
            print(f"  {objective:<12}" + "".join(f"{c:>24}" for c in cells))
        cells = []
        for mode in MODES:
            try:
                result = plan(robot, start, goal, zone=zone, mode=mode, objective="time", transcription=transcription)
                cells.append(f"{result.duration_s:9.4f} s")
            except SolverError as exc:
                cells.append(f"failed: {str(exc)[:14]}")
        print(f"  {'time':<12}" + "".join(f"{c:>24}" for c in cells))
    print("cells: objective value (energy on the dense samples, share of time inside the zone); "
          "naive's time is the shortest straight line within the limits")
    return 0


if __name__ == "__main__":
    sys.exit(main())
