"""The B-spline planner's energy against Hermite–Simpson's on seeded pairs, in one run (the guard).

    python scripts/benchmarks/bench_planning_guard.py [--pairs 20] [--seed 7] [--factors 2]
                                                      [--modes inside,free] [--spans 80]
                                                      [--starts direct,coarse]

rpr3 with its default zone; ``--pairs`` start/goal pairs inside it from ``--seed``
(``zonetraj.zones.pairs_in_zone``), each planned for minimum energy at T = factor × its
shortest straight-line duration, by Hermite–Simpson at N = 50 (the planner before the B-spline)
and by the B-spline at each of ``--spans`` knot spans (80 is the default) with ``--starts``
(``SolverOptions.starts``: both by default, or one of them). Prints, per pair,
each B-spline plan's dense energy relative to Hermite–Simpson's (and ``HS`` where its solve fell
back to Hermite–Simpson) and IPOPT seconds, then per factor, mode and spans: the median and worst relative
energy — the guard is +0.5 % and +2 % (tests/planning/test_guard.py asserts it at the
defaults) — and the IPOPT time against Hermite–Simpson's. A pair whose Hermite–Simpson plan
fails has no reference and is listed, not counted.
"""

from __future__ import annotations

import argparse
import statistics
import sys

from zonetraj.errors import ZonetrajError
from zonetraj.model import Limits, load_robot
from zonetraj.planning import STARTS, PlanOptions, SolverOptions, TranscriptionOptions, plan, shortest_naive_duration
from zonetraj.zones import analyze, pairs_in_zone

HERMITE_SIMPSON = TranscriptionOptions(representation="hermite_simpson", intervals=50)


def csv_of(kind):
    return lambda text: [kind(part) for part in text.split(",")]


def solve(robot, zone, pair, mode: str, duration_s: float, transcription: TranscriptionOptions,
          solver: SolverOptions = SolverOptions()):
    """(dense energy J, IPOPT s, "BS" or "HS"), or None with the error printed."""
    try:
        result = plan(robot, *pair, zone=zone, mode=mode, duration_s=duration_s,
                      options=PlanOptions(transcription=transcription, solver=solver))
    except ZonetrajError as error:
        print(f"  {mode} {transcription.representation} {transcription.intervals}: {error}", file=sys.stderr)
        return None
    return result.energy_J, result.wall_time_s, "BS" if result.representation == "bspline" else "HS"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=20)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--factors", type=csv_of(float), default=[2.0], help="T ÷ the shortest straight line")
    parser.add_argument("--modes", type=csv_of(str), default=["inside", "free"])
    parser.add_argument("--spans", type=csv_of(int), default=[80], help="B-spline knot spans to compare")
    parser.add_argument("--starts", type=csv_of(str), default=list(STARTS), help="the B-spline's starts")
    args = parser.parse_args()
    solver = SolverOptions(starts=tuple(args.starts))
    robot = load_robot("rpr3")
    zone = analyze(robot).zone
    limits = Limits.for_robot(robot)
    pairs = pairs_in_zone(robot, zone, args.pairs, args.seed)
    summary = []
    for factor in args.factors:
        for mode in args.modes:
            print(f"T = {factor:g} × shortest, {mode}: B-spline ({' and '.join(solver.starts)}) energy vs "
                  "Hermite–Simpson N = 50 per pair")
            changes = {k: [] for k in args.spans}
            times = dict.fromkeys(args.spans, 0.0)
            reference_time = 0.0
            for i, pair in enumerate(pairs):
                print(f"bench: factor {factor:g} {mode} pair {i}", file=sys.stderr, flush=True)
                duration_s = factor * shortest_naive_duration(robot, *pair, limits)
                reference = solve(robot, zone, pair, mode, duration_s, HERMITE_SIMPSON)
                if reference is None:
                    print(f"  pair {i:2d}: no Hermite–Simpson reference (listed, not counted)")
                    continue
                reference_time += reference[1]
                cells = []
                for k in args.spans:
                    result = solve(robot, zone, pair, mode, duration_s, TranscriptionOptions(intervals=k), solver)
                    if result is None:
                        cells.append(f"{k} spans: failed")
                        continue
                    changes[k].append(result[0] / reference[0] - 1)
                    times[k] += result[1]
                    cells.append(f"{k} spans {100 * changes[k][-1]:+7.2f} % {result[1]:6.2f} s {result[2]}")
                print(f"  pair {i:2d} T = {duration_s:6.3f} s  HS50 {reference[0]:8.4f} J {reference[1]:6.2f} s   "
                      + "   ".join(cells))
            for k in args.spans:
                if changes[k]:
                    summary.append(f"T = {factor:g} × shortest, {mode:<7} {k:>4} spans: median "
                                   f"{100 * statistics.median(changes[k]):+.2f} %, "
                                   f"worst {100 * max(changes[k]):+.2f} % "
                                   f"over {len(changes[k])} pairs; IPOPT time {times[k] / reference_time:.2f}× "
                                   "Hermite–Simpson's")
    print("\n".join(["", "guard: median ≤ +0.5 %, worst ≤ +2 %", *summary]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
