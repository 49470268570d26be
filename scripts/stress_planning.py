"""Stress test of the planner: many random start/goal pairs, every outcome accounted for.

    python scripts/stress_planning.py --pairs N --seed S [--model rpr3] [--intervals K] [--max-cpu-time SECONDS]

Pair i gets a mode (inside, free, outside) and an objective (energy at a fixed T, or time with a
free final time) in turn, so every combination is covered evenly; its endpoints are drawn from
the seed — for inside in one connected part of the zone (``zonetraj.zones.pairs_in_zone``, no
projection), otherwise uniformly in the joint box — and an energy plan's T is 1.2–3 times the
straight line's shortest feasible T. Every plan ends as one of:

- a success that passes this script's own dense check (below);
- a clean failure: ``SolverError`` or ``InputError``, counted by status (IPOPT's, or the class);
- an unexpected exception: any other class, printed with its traceback's last line;
- a false success: a plan returned that fails the dense check.

The dense check is written apart from the planner's own checks: the motion sampled at 10× the
density of the planner's dense check (100 samples per interval), τ recomputed with
``robot.dynamics.inverse``, and the endpoints, rest at both ends, the joint box, the velocity,
acceleration and effort limits (within 2 %; scripts/stress_laws.py checks laws to 1e-6), a fixed
T, and for inside g(q) ≤ 1e-6 (the planner's zone tolerance) at every sample. Then the wall-time
percentiles of the plan calls. Ctrl-C stops the run and prints what ran so far.
"""

from __future__ import annotations

import argparse
import collections
import sys
import time
import traceback
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from zonetraj.errors import InputError, SolverError
from zonetraj.model import Limits, Robot, load_robot
from zonetraj.planning import Plan, PlanOptions, SolverOptions, TranscriptionOptions, plan, shortest_naive_duration
from zonetraj.zones import Zone, analyze, pairs_in_zone

MODES = ("inside", "free", "outside")
OBJECTIVES = ("energy", "time")
DURATION_FACTORS = (1.2, 3.0)  # an energy plan's T over the straight line's shortest feasible T
DENSER = 10  # samples per interval over the planner's dense check
ENDPOINT_TOLERANCE = 1e-6  # rad or m
REST_TOLERANCE = 1e-6  # rad/s or m/s
LIMIT_TOLERANCE = 0.02  # a fraction of each limit; scripts/stress_laws.py checks the laws to 1e-6
ZONE_TOLERANCE = 1e-6  # the planner's POINT_TOLERANCE for the zone, units of g


@dataclass(frozen=True)
class Case:
    """One planning problem of the run."""

    index: int
    mode: str
    objective: str
    start: np.ndarray
    goal: np.ndarray
    duration_factor: float | None  # T over the straight line's shortest feasible T; None: free T


def cases(robot: Robot, zone: Zone, limits: Limits, count: int, seed: int) -> list[Case]:
    """``count`` cases, modes and objectives in turn, endpoints and duration factors from ``seed``."""
    rng = np.random.default_rng(seed)
    combinations = [(mode, objective) for mode in MODES for objective in OBJECTIVES]
    chosen = [combinations[i % len(combinations)] for i in range(count)]
    inside = iter(pairs_in_zone(robot, zone, sum(mode == "inside" for mode, _ in chosen), seed, project=False)
                  if any(mode == "inside" for mode, _ in chosen) else [])
    low, high = robot.bounds.T
    drawn = []
    for index, (mode, objective) in enumerate(chosen):
        start, goal = next(inside) if mode == "inside" else (rng.uniform(low, high), rng.uniform(low, high))
        factor = rng.uniform(*DURATION_FACTORS) if objective == "energy" else None
        drawn.append(Case(index, mode, objective, start, goal, factor))
    return drawn


def dense_problems(robot: Robot, zone: Zone, limits: Limits, case: Case, duration_s: float | None,
                   result: Plan) -> list[str]:
    """What ``result`` of ``case`` at T = ``duration_s`` (None: free) breaks on samples 10× denser
    than the planner's dense check (empty: nothing)."""
    per_interval = DENSER * result.dense_per_interval
    _, q, qd, qdd = result.motion.sample(per_interval)
    tau = robot.dynamics.inverse(q, qd, qdd)
    problems = []
    if duration_s is not None and abs(result.duration_s - duration_s) > 1e-9 * duration_s:
        problems.append(f"duration {result.duration_s:.9g} s, asked {duration_s:.9g} s")
    for name, value, target in (("start", q[0], case.start), ("goal", q[-1], case.goal)):
        if np.abs(value - target).max() > ENDPOINT_TOLERANCE:
            problems.append(f"{name} off by {np.abs(value - target).max():.3g}")
    if np.abs(qd[[0, -1]]).max() > REST_TOLERANCE:
        problems.append(f"not at rest at the ends: |q̇| {np.abs(qd[[0, -1]]).max():.3g}")
    low, high = robot.bounds.T
    box = np.maximum(low - q, q - high).max()
    if box > ENDPOINT_TOLERANCE:
        problems.append(f"outside the joint box by {box:.3g}")
    for name, values, limit in (("velocity", qd, limits.velocity), ("acceleration", qdd, limits.acceleration),
                                ("effort", tau, limits.effort)):
        excess = (np.abs(values) / limit - 1).max()
        if excess > LIMIT_TOLERANCE:
            problems.append(f"{name} beyond its limit by {excess:.2%}")
    if case.mode == "inside":
        g = float(zone.g(q).max())
        if g > ZONE_TOLERANCE:
            problems.append(f"leaves the zone: g = {g:.3g}")
    return problems


def describe(case: Case) -> str:
    T = "free T" if case.duration_factor is None else f"T = {case.duration_factor:.3g}× the shortest"
    return (f"#{case.index} {case.mode}/{case.objective} {np.round(case.start, 4).tolist()} -> "
            f"{np.round(case.goal, 4).tolist()}, {T}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pairs", type=int, default=100, help="how many pairs (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="the seed of the pairs (default 0)")
    parser.add_argument("--model", default="rpr3", help="MJCF file or built-in name (default rpr3)")
    parser.add_argument("--intervals", type=int, help="the B-spline's knot spans (default: the planner's)")
    parser.add_argument("--max-cpu-time", type=float, default=SolverOptions.max_cpu_time_s,
                        help=f"CPU-time cap of one IPOPT solve, s (default {SolverOptions.max_cpu_time_s:g})")
    args = parser.parse_args()
    if args.pairs < 1:
        parser.error("--pairs must be at least 1")

    robot = load_robot(args.model)
    zone = analyze(robot).zone
    limits = Limits.for_robot(robot)
    transcription = TranscriptionOptions(intervals=args.intervals)
    solver = SolverOptions(max_cpu_time_s=args.max_cpu_time)
    drawn = cases(robot, zone, limits, args.pairs, args.seed)
    print(f"{robot.name}: {len(drawn)} pairs from seed {args.seed}, modes {', '.join(MODES)} × objectives "
          f"{', '.join(OBJECTIVES)}; zone fraction {zone.fraction:.3f}")

    successes = 0
    clean: collections.Counter[str] = collections.Counter()
    unexpected: list[str] = []
    false: list[str] = []
    times: list[float] = []
    interrupted = False
    try:
        for case in tqdm(drawn, desc="stress", unit="pair", file=sys.stderr, dynamic_ncols=True):
            started = time.perf_counter()
            try:
                duration = (None if case.duration_factor is None
                            else case.duration_factor * shortest_naive_duration(robot, case.start, case.goal, limits))
                result = plan(robot, case.start, case.goal, zone=zone, mode=case.mode, objective=case.objective,
                              duration_s=duration,
                              options=PlanOptions(limits=limits, transcription=transcription, solver=solver))
            except SolverError as exc:
                clean[f"SolverError {exc.status or exc.violated}"] += 1
            except InputError as exc:
                clean[f"InputError {str(exc).split(':')[0]}"] += 1
            except Exception as exc:  # exactly what this script is here to count
                last = traceback.format_exception(exc)[-1].strip()
                unexpected.append(f"{describe(case)}: {last}")
            else:
                problems = dense_problems(robot, zone, limits, case, duration, result)
                if problems:
                    false.append(f"{describe(case)}: {'; '.join(problems)}")
                else:
                    successes += 1
            times.append(time.perf_counter() - started)
    except KeyboardInterrupt:
        interrupted = True

    ran = len(times)
    print(f"\n{ran} of {len(drawn)} pairs planned{' (interrupted)' if interrupted else ''}")
    print(f"successes (passing the dense check): {successes}")
    print(f"clean failures: {sum(clean.values())}")
    for status, count in clean.most_common():
        print(f"  {count:5d}  {status}")
    print(f"unexpected exceptions: {len(unexpected)}")
    for line in unexpected:
        print(f"  {line}")
    print(f"false successes (fail the dense check at {DENSER}× density): {len(false)}")
    for line in false:
        print(f"  {line}")
    if times:
        p50, p90, p99 = np.percentile(times, [50, 90, 99])
        print(f"plan wall time, s: p50 {p50:.2f}, p90 {p90:.2f}, p99 {p99:.2f}, max {max(times):.2f}, "
              f"total {sum(times):.1f}")
    return 1 if unexpected or false or interrupted else 0


if __name__ == "__main__":
    sys.exit(main())
