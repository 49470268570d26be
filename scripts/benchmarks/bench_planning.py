"""Benchmark of the planner's NLP: IPOPT solve time per mode, rpr3 at N = 50 and 100, and a 7-joint arm.

Each problem is solved ``--repeats`` times from the same warm start (the straight line); the
table gives the median wall time of the IPOPT call (IPOPT and its compiled callbacks), IPOPT's
iterations and the time per iteration. "first" is the first solve of the process including
building the NLP and loading — or, on a cold cache, generating and compiling — its C code
(``--cold`` empties the NLP cache first to measure that). The target is ≤ 0.5 s for rpr3
inside/energy at N = 100 on one core (the last line: met or not, and how many iterations it
allows at the measured time per iteration); the ratio column divides each median by the free-mode
median of the same arm and N, measured in the same run; "stages" tells whether the stage
functions ran compiled (C) or in CasADi's virtual machine (VM: no C compiler).

    python scripts/benchmarks/bench_planning.py [--repeats 5] [--zone7 DIR/zone.json] [--rpr3-only] [--cold]

The 7-joint arm is the built-in ``chain7`` at N = 10 and 20 (its stage functions compile in
13–23 s the first time); its zone comes from ``--zone7`` (a ``zonetraj analyze`` of that
model, ~1 min) and its inside row is skipped without one.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from zonetraj._core.compiled import cache_dir
from zonetraj.model import Limits, load_robot, mechanical_energy_J
from zonetraj.planning import Objective, ZoneConstraint, ZoneModeOptions, shortest_naive_duration, straight_line_knots
from zonetraj.planning._transcription import NLPProblem, PlanningNLP, Structure
from zonetraj.zones import analyze, load_zone

RPR3_PAIR = (np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5]))
CHAIN7_PAIR = (np.array([0.0, 0.3, 0.0, -1.5, 0.0, 1.5, 0.0]), np.array([1.5, -0.2, 0.5, -1.0, 0.5, 2.0, 0.5]))
DURATION_S = 2.0
TARGET_S = 0.5  # rpr3 inside/energy at N = 100, on one core


def measure(robot, zone, mode: str, start, goal, intervals: int, repeats: int) -> dict:
    limits = Limits.for_robot(robot)
    constraint = None
    if mode in ("inside", "outside"):
        constraint = ZoneConstraint.of(zone, mode, ZoneModeOptions(), start, goal)
    problem = NLPProblem(robot=robot, start=start, goal=goal, intervals=intervals, duration_s=DURATION_S,
                         limits=limits, objective=Objective.for_limits("energy", limits.effort),
                         zone_constraint=constraint, guess=straight_line_knots(start, goal, DURATION_S, intervals))
    started = time.perf_counter()
    nlp = PlanningNLP.of(Structure.of(problem), intervals, {})
    first = nlp.solve(problem)
    first_s = time.perf_counter() - started
    times, iterations = [], first.iterations
    for _ in range(repeats):
        solution = nlp.solve(problem)
        times.append(solution.wall_time_s)
        iterations = solution.iterations
    median = statistics.median(times)
    energy = energy_J(robot, solution.knots)
    return {"status": solution.status, "first_s": first_s, "median_s": median, "iterations": iterations,
            "ms_per_iteration": 1e3 * median / max(iterations, 1), "energy": energy, "compiled": solution.compiled}


def energy_J(robot, knots) -> float:
    """∫Σ|τᵢq̇ᵢ| dt of the motion on 10 samples per interval."""
    t, q, qd, qdd = knots.sample(10)
    return mechanical_energy_J(t, robot.dynamics.inverse(q, qd, qdd), qd)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--zone7", type=Path, help="zone.json of models/chain7.xml (its inside row needs it)")
    parser.add_argument("--rpr3-only", action="store_true", help="skip the 7-joint arm (minutes)")
    parser.add_argument("--cold", action="store_true", help="delete the compiled NLPs first (first = cold build)")
    args = parser.parse_args()
    if args.cold:
        for library in cache_dir().glob("zt_stages_*.so"):
            library.unlink()
    rpr3 = load_robot("rpr3")
    chain7 = load_robot("chain7")
    # chain7's zone (α = 0.1, union of its 175 varying elements) covers the whole box, so its
    # outside mode has nothing to avoid and is left out; its inside stages (g sums 175 elements)
    # are the slowest to evaluate, so only N = 10 has an inside row.
    rpr3_modes = ("free", "inside", "outside")
    cases = [(rpr3, analyze(rpr3).zone, RPR3_PAIR, {50: rpr3_modes, 100: rpr3_modes}, args.repeats),
             (chain7, load_zone(args.zone7) if args.zone7 else None, CHAIN7_PAIR, {10: ("free", "inside"), 20: ("free",)},
              args.repeats)]
    cases = cases[:1] if args.rpr3_only else cases
    print(f"{'arm':<7}{'N':>5}  {'mode':<8}{'status':<18}{'first s':>9}{'median s':>10}{'iter':>6}"
          f"{'ms/iter':>9}{'ratio':>7}{'energy J':>10}{'stages':>8}")
    for robot, zone, (start, goal), sizes, repeats in cases:
        feasible = shortest_naive_duration(robot, start, goal, Limits.for_robot(robot), 50, 10)
        if feasible > DURATION_S:
            print(f"{robot.name}: the straight line needs {feasible:.3g} s > {DURATION_S} s", file=sys.stderr)
        for intervals, modes in sizes.items():
            baseline = None
            for mode in modes:
                if mode != "free" and zone is None:
                    continue
                print(f"bench: {robot.name} N={intervals} {mode}", file=sys.stderr, flush=True)
                row = measure(robot, zone, mode, start, goal, intervals, repeats)
                baseline = baseline or row["median_s"]
                print(f"{robot.name:<7}{intervals:>5}  {mode:<8}{row['status']:<18}{row['first_s']:>9.3f}"
                      f"{row['median_s']:>10.3f}{row['iterations']:>6}{row['ms_per_iteration']:>9.2f}"
                      f"{row['median_s'] / baseline:>7.2f}{row['energy']:>10.4f}"
                      f"{'C' if row['compiled'] else 'VM':>8}", flush=True)
                if robot is rpr3 and intervals == 100 and mode == "inside":
                    target_row = row
    print("naive: not optimized (a straight line evaluated in ~1 ms)")
    met = "met" if target_row["median_s"] <= TARGET_S else "NOT met"
    print(f"target ≤ {TARGET_S} s for rpr3 inside/energy at N = 100: {met} ({target_row['median_s']:.2f} s = "
          f"{target_row['iterations']} iterations × {target_row['ms_per_iteration']:.1f} ms; at that time per "
          f"iteration the target allows {int(1e3 * TARGET_S / target_row['ms_per_iteration'])} iterations)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
