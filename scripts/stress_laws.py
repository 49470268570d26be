"""Every successful plan's own law passes its check: many random pairs × modes × durations.

    python scripts/stress_laws.py [--arm rpr3] [--pairs 60] [--seed 0] [--factors 1.3,2,4]

The pairs are drawn from the seed inside the arm's default zone (``zonetraj.study.draw_pairs``,
as ``zonetraj run`` draws them), and each is planned for energy in the modes inside, free,
outside and line at T = each factor × the straight line's shortest T within the limits
(``zonetraj.study.pair_duration``). Each successful plan's ``nlp`` law (the plan sampled at
1 kHz, ``zonetraj.plan_law``) is checked: ranges, velocity/acceleration/effort limits to 1e-6,
the zone for inside plans, consistency and τ = inverse dynamics. Printed: the counts — cases,
plan successes, plan failures by IPOPT status, law passes and law failures, each failure with
its case and message. Progress on stderr; Ctrl-C stops the run and prints the counts so far.
Exit status 1 if a law failed.

``--arm ur5 --pairs 3`` runs three UR5 pairs (needs ``pip install "zonetraj[arms]"``; a UR5
plan takes minutes).
"""

from __future__ import annotations

import argparse
import collections
import sys
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

import zonetraj
from zonetraj.errors import SolverError
from zonetraj.model import Limits, Robot
from zonetraj.planning import PlanOptions
from zonetraj.study import Pair, draw_pairs, pair_duration
from zonetraj.zones import Zone

MODES = ("inside", "free", "outside", "line")
FACTORS = (1.3, 2.0, 4.0)  # T over the straight line's shortest within the limits


@dataclass(frozen=True)
class Outcome:
    """One case: its description, whether the plan succeeded, its IPOPT status, and the law's
    failure (None: it passed, or there was no plan)."""

    case: str
    planned: bool
    status: str
    law_failure: str | None


def outcome(robot: Robot, zone: Zone, limits: Limits, pair: Pair, mode: str, factor: float) -> Outcome:
    """Plan ``pair`` in ``mode`` at ``factor`` × its shortest T and check the plan's nlp law."""
    case = (f"{pair.name} {mode} T = {factor:g}× {np.round(pair.start, 4).tolist()} -> "
            f"{np.round(pair.goal, 4).tolist()}")
    duration = pair_duration(robot, pair.start, pair.goal, limits, factor)
    try:
        plan = zonetraj.plan(robot, pair.start, pair.goal, zone=zone, mode=mode, objective="energy",
                             duration_s=duration, options=PlanOptions(limits=limits))
    except SolverError as exc:
        return Outcome(case, False, exc.status or type(exc).__name__, None)
    try:
        zonetraj.plan_law(robot, plan, "nlp", zone=zone)
    except SolverError as exc:
        return Outcome(case, True, plan.solver_status, str(exc))
    return Outcome(case, True, plan.solver_status, None)


def outcomes(robot: Robot, zone: Zone, pairs: list[Pair], modes=MODES, factors=FACTORS,
             progress: bool = False, stop_on_interrupt: bool = False) -> list[Outcome]:
    """Every pair × mode × factor's :class:`Outcome`, in that order; with ``stop_on_interrupt``,
    Ctrl-C ends the run with the outcomes so far."""
    limits = Limits.for_robot(robot)
    grid = [(pair, mode, factor) for pair in pairs for mode in modes for factor in factors]
    results: list[Outcome] = []
    try:
        for case in tqdm(grid, file=sys.stderr, disable=not progress):
            results.append(outcome(robot, zone, limits, *case))
            if progress and results[-1].law_failure is not None:
                tqdm.write(f"law failed: {results[-1].case}: {results[-1].law_failure}", file=sys.stderr)
    except KeyboardInterrupt:
        if not stop_on_interrupt:
            raise
        print(f"interrupted after {len(results)} of {len(grid)} cases", file=sys.stderr)
    return results


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--arm", default="rpr3", help="MJCF/URDF file, built-in or named arm (default rpr3)")
    parser.add_argument("--pairs", type=int, default=60, help="how many pairs (default 60)")
    parser.add_argument("--seed", type=int, default=0, help="the seed of the pairs (default 0)")
    parser.add_argument("--factors", default=",".join(f"{f:g}" for f in FACTORS),
                        help="T over the straight line's shortest, comma-separated (default 1.3,2,4)")
    args = parser.parse_args()
    if args.pairs < 1:
        parser.error("--pairs must be at least 1")
    factors = tuple(float(f) for f in args.factors.split(","))

    robot = zonetraj.load_robot(args.arm)
    print(f"{robot.name}: analyzing its zone …", file=sys.stderr, flush=True)
    zone = zonetraj.analyze(robot).zone
    pairs = draw_pairs(robot, zone, args.pairs, seed=args.seed)
    results = outcomes(robot, zone, pairs, MODES, factors, progress=True, stop_on_interrupt=True)
    planned = [r for r in results if r.planned]
    failed_plans = collections.Counter(r.status for r in results if not r.planned)
    failed_laws = [r for r in planned if r.law_failure is not None]
    print(f"{robot.name}: {len(pairs)} pairs (seed {args.seed}) × {', '.join(MODES)} × T = "
          f"{', '.join(f'{f:g}' for f in factors)}× the shortest: {len(results)} cases run")
    print(f"plans: {len(planned)} succeeded, {sum(failed_plans.values())} failed"
          + "".join(f"; {status} {count}" for status, count in sorted(failed_plans.items())))
    print(f"nlp laws of the successful plans: {len(planned) - len(failed_laws)} passed their check, "
          f"{len(failed_laws)} failed")
    for r in results:
        if not r.planned:
            print(f"  plan failed ({r.status}): {r.case}")
    for r in failed_laws:
        print(f"  law failed: {r.case}: {r.law_failure}")
    return 1 if failed_laws else 0


if __name__ == "__main__":
    sys.exit(main())
