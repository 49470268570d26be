"""The B-spline planner's energy against Hermite–Simpson's on seeded pairs, in one run (the guard).

    python scripts/benchmarks/bench_planning_guard.py [--pairs 20] [--seed 29] [--factors 1.3,2,4]
                                                      [--modes inside,free] [--spans 80]
                                                      [--starts direct] [--reference 100]

rpr3 with its default zone; ``--pairs`` start/goal pairs inside it from ``--seed``
(``zonetraj.zones.pairs_in_zone``; 29 is a seed no default was tuned on), each planned for
minimum energy at T = factor × its shortest straight-line duration, by Hermite–Simpson at
N = ``--reference`` (100: the accurate reference) and by the B-spline at each of ``--spans``
knot spans (80 is the default) with ``--starts`` (``SolverOptions.starts``; the default's
``direct``, or ``direct,coarse``). Prints, per pair, each B-spline plan's dense energy relative to
Hermite–Simpson's (and ``HS`` where its solve fell back to Hermite–Simpson) and IPOPT seconds,
then per factor, mode and spans, and over all of them: the median and worst relative energy —
the guard is +0.5 % and +2 % (tests/planning/test_guard.py asserts it on a subset) — and the
B-spline's IPOPT time and CPU time (the process's, of the whole ``plan`` call) against
Hermite–Simpson's. A pair whose Hermite–Simpson plan fails has no reference and is listed, not
counted.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

from zonetraj.errors import ZonetrajError
from zonetraj.model import Limits, load_robot
from zonetraj.planning import PlanOptions, SolverOptions, TranscriptionOptions, plan, shortest_naive_duration
from zonetraj.zones import analyze, pairs_in_zone

MEDIAN_GUARD, WORST_GUARD = 0.005, 0.02


def csv_of(kind):
    return lambda text: [kind(part) for part in text.split(",")]


def solve(robot, zone, pair, mode: str, duration_s: float, transcription: TranscriptionOptions,
          solver: SolverOptions | None = None):
    """(dense energy J, IPOPT s, CPU s of the plan call, "BS" or "HS"), or None with the error printed."""
    started = time.process_time()
    try:
        result = plan(robot, *pair, zone=zone, mode=mode, duration_s=duration_s,
                      options=PlanOptions(transcription=transcription, solver=solver or SolverOptions()))
    except ZonetrajError as error:
        print(f"  {mode} {transcription.representation} {transcription.intervals}: {error}", file=sys.stderr)
        return None
    cpu_s = time.process_time() - started
    return result.energy_J, result.wall_time_s, cpu_s, "BS" if result.representation == "bspline" else "HS"


class Tally:
    """Relative energies and summed times of the B-spline against the reference's."""

    def __init__(self) -> None:
        self.changes: list[float] = []
        self.ipopt_s = self.cpu_s = self.reference_ipopt_s = self.reference_cpu_s = 0.0

    def add(self, result, reference) -> None:
        self.changes.append(result[0] / reference[0] - 1)
        self.ipopt_s += result[1]
        self.cpu_s += result[2]
        self.reference_ipopt_s += reference[1]
        self.reference_cpu_s += reference[2]

    def line(self, label: str, reference_label: str) -> str:
        return (f"{label}: median {100 * statistics.median(self.changes):+.2f} %, worst "
                f"{100 * max(self.changes):+.2f} % over {len(self.changes)} pairs; IPOPT time "
                f"{self.ipopt_s / self.reference_ipopt_s:.2f}×, CPU time {self.cpu_s / self.reference_cpu_s:.2f}× "
                f"{reference_label}'s")

    def within(self) -> bool:
        return statistics.median(self.changes) <= MEDIAN_GUARD and max(self.changes) <= WORST_GUARD


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=20)
    parser.add_argument("--seed", type=int, default=29)
    parser.add_argument("--factors", type=csv_of(float), default=[1.3, 2.0, 4.0], help="T ÷ the shortest straight line")
    parser.add_argument("--modes", type=csv_of(str), default=["inside", "free"])
    parser.add_argument("--spans", type=csv_of(int), default=[80], help="B-spline knot spans to compare")
    parser.add_argument("--starts", type=csv_of(str), default=list(SolverOptions().starts),
                        help="the B-spline's starts (default: the planner's)")
    parser.add_argument("--reference", type=int, default=100, help="Hermite–Simpson intervals of the reference")
    args = parser.parse_args()
    solver = SolverOptions(starts=tuple(args.starts))
    reference_scheme = TranscriptionOptions(representation="hermite_simpson", intervals=args.reference)
    reference_label = f"Hermite–Simpson N = {args.reference}"
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    robot = load_robot("rpr3")
    zone = analyze(robot).zone
    limits = Limits.for_robot(robot)
    pairs = pairs_in_zone(robot, zone, args.pairs, args.seed)
    summary, overall = [], {k: Tally() for k in args.spans}
    for factor in args.factors:
        for mode in args.modes:
            print(f"T = {factor:g} × shortest, {mode}: B-spline ({' and '.join(solver.starts)}) energy vs "
                  f"{reference_label} per pair")
            tallies = {k: Tally() for k in args.spans}
            for i, pair in enumerate(pairs):
                print(f"bench: factor {factor:g} {mode} pair {i}", file=sys.stderr, flush=True)
                duration_s = factor * shortest_naive_duration(robot, *pair, limits)
                reference = solve(robot, zone, pair, mode, duration_s, reference_scheme)
                if reference is None:
                    print(f"  pair {i:2d}: no Hermite–Simpson reference (listed, not counted)")
                    continue
                cells = []
                for k in args.spans:
                    result = solve(robot, zone, pair, mode, duration_s, TranscriptionOptions(intervals=k), solver)
                    if result is None:
                        cells.append(f"{k} spans: failed")
                        continue
                    tallies[k].add(result, reference)
                    overall[k].add(result, reference)
                    cells.append(f"{k} spans {100 * tallies[k].changes[-1]:+7.2f} % {result[1]:6.2f} s {result[3]}")
                print(f"  pair {i:2d} T = {duration_s:6.3f} s  HS{args.reference} {reference[0]:8.4f} J "
                      f"{reference[1]:6.2f} s   " + "   ".join(cells))
            summary += [tallies[k].line(f"T = {factor:g} × shortest, {mode:<7} {k:>4} spans", reference_label)
                        for k in args.spans if tallies[k].changes]
    summary += [overall[k].line(f"all, {k} spans", reference_label) + (" — within" if overall[k].within() else
                                                                         " — NOT within")
                for k in args.spans if overall[k].changes]
    print("\n".join(["", f"guard: median ≤ {100 * MEDIAN_GUARD:+.1f} %, worst ≤ {100 * WORST_GUARD:+.0f} %",
                     *summary]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
