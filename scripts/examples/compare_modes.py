"""The objective of each planning mode side by side, for two representative rpr3 start/goal pairs.

    python scripts/examples/compare_modes.py [--representation bspline|hermite_simpson] [--intervals K]
                                             [--duration 2]

Shows the planning stage: one zone, then the same motion planned in every mode of
zonetraj.planning.MODES (in that order: inside the zone, free of it, outside it, the naive
straight line, and the straight line with optimized timing). For each pair and each of the
objectives energy and effort (fixed duration), prints every mode's objective value, its energy
∫Σ|τq̇|dt on the dense samples, and the fraction of the time spent inside the zone; then the
minimum time of each mode. About 15 s with a warm compile cache, a few minutes without.
"""

from __future__ import annotations

import argparse
import sys

from zonetraj import analyze, load_robot, plan
from zonetraj.errors import ZonetrajError
from zonetraj.planning import (
    MODES,
    NEEDS_DURATION,
    REPRESENTATIONS,
    PlanOptions,
    TranscriptionOptions,
    default_intervals,
)

PAIRS = {"A": ([0.5, 0.3, 0.0], [2.5, -0.22, 1.5]), "B": ([0.0, -0.2, -1.0], [3.0, -0.2, 1.0])}  # start, goal


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--representation", choices=REPRESENTATIONS, default="bspline", help="the planner's motion")
    parser.add_argument("--intervals", type=int, help="its knot spans or intervals (default: the representation's)")
    parser.add_argument("--duration", type=float, default=2.0, help="T of the energy and effort plans, s")
    args = parser.parse_args()

    # 1. The arm and its zone (zonetraj's default α and combination), shared by every plan.
    robot = load_robot("rpr3")
    zone = analyze(robot).zone
    transcription = TranscriptionOptions(representation=args.representation, intervals=args.intervals)
    intervals = args.intervals or default_intervals(args.representation)

    for name, (start, goal) in PAIRS.items():
        route = " -> ".join(f"({', '.join(f'{x:g}' for x in q)})" for q in (start, goal))
        print(f"pair {name}: {route}, T = {args.duration:g} s, {args.representation} with {intervals} intervals")
        print(f"  {'objective':<12}" + "".join(f"{mode:>24}" for mode in MODES))

        # 2. At the fixed duration T, each mode minimizes energy, then effort. The Plan reports the
        #    objective it reached, the energy and the share of time in the zone on dense samples.
        for objective in NEEDS_DURATION:  # energy and effort
            cells = []
            for mode in MODES:
                print(f"compare: {name} {objective} {mode}", file=sys.stderr, flush=True)
                try:
                    result = plan(robot, start, goal, zone=zone, mode=mode, objective=objective,
                                  duration_s=args.duration, options=PlanOptions(transcription=transcription))
                except ZonetrajError as exc:  # e.g. mode line with Hermite–Simpson
                    cells.append(f"failed: {str(exc)[:14]}")
                    continue
                cells.append(f"{result.objective_value:9.4f} ({result.energy_J:6.3f} J, "
                             f"{result.zone_time_fraction:4.0%})")
            print(f"  {objective:<12}" + "".join(f"{c:>24}" for c in cells))

        # 3. With the duration free, each mode's minimum time (naive: the shortest straight line
        #    within the limits). A plan the solver cannot finish raises SolverError (a ZonetrajError).
        cells = []
        for mode in MODES:
            print(f"compare: {name} time {mode}", file=sys.stderr, flush=True)
            try:
                result = plan(robot, start, goal, zone=zone, mode=mode, objective="time",
                              options=PlanOptions(transcription=transcription))
                cells.append(f"{result.duration_s:9.4f} s")
            except ZonetrajError as exc:
                cells.append(f"failed: {str(exc)[:14]}")
        print(f"  {'time':<12}" + "".join(f"{c:>24}" for c in cells))
    print("cells: objective value (energy on the dense samples, share of time inside the zone); "
          "naive's time is the shortest straight line within the limits")
    return 0


if __name__ == "__main__":
    sys.exit(main())
