"""Benchmark of the energy–time fronts of a 4-move rpr3 cycle, against cold plans in the same run.

    python scripts/benchmarks/bench_cells.py [--mode inside|free] [--points 8] [--recheck 1]
                                             [--takt-share 0.5]

The cycle home → pick → place → via → home (CYCLE below, every point inside rpr3's zone with
the analysis defaults). After a warm-up (one time-optimal and one energy plan on another pair,
which compiles the planner's stages for the zone and the mode), each move's front by
``zonetraj.cells.front.energy_time_front`` (``--points`` points, span 3, ``--recheck`` cold
re-checks), CPU time by ``time.process_time``: the whole cycle's fronts (the issue's target:
≤ 30 s), the time-optimal plans, the points (warm continuation, with any solve from the held
neighbour) and the re-checks, and the share of one point. The baseline: a cold plan (from the
straight line) at every point's duration, the same ``moves × points`` plans: its CPU time, the
ratio warm continuation ÷ cold, and the range of the energy differences (the first warm solve's
and the front's point's, against the cold plan's). Then the takt split at
Σ T_min + dwell + ``--takt-share`` of the fronts' range, by the three strategies.
Times depend on the machine's load (printed); the ratios are of one run.
"""

from __future__ import annotations

import argparse
import itertools
import os
import time

import numpy as np

from zonetraj.cells.front import FrontOptions, energy_time_front, plan_energy_J
from zonetraj.cells.takt import speed_override_split, split_takt, time_optimal_wait_split
from zonetraj.model import load_robot
from zonetraj.planning import PlanOptions, plan
from zonetraj.zones import analyze

POINTS = {"home": [0.5, 0.3, 0.0], "pick": [2.5, -0.22, 1.5], "place": [3.65, -0.2, 0.81],
          "via": [1.88, -0.08, -2.22]}
CYCLE = ("home", "pick", "place", "via", "home")
WARM_UP_PAIR = (np.array([0.06, -0.13, -1.99]), np.array([2.16, -0.07, 2.2]))
DWELL_S = 1.0  # the cycle's dwells in all, s
TARGET_S = 30.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=("inside", "free"), default="inside")
    parser.add_argument("--points", type=int, default=8)
    parser.add_argument("--recheck", type=int, default=1)
    parser.add_argument("--takt-share", type=float, default=0.5)
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    robot = load_robot("rpr3")
    zone = analyze(robot).zone
    options = PlanOptions()

    started = time.process_time()
    warm_up = plan(robot, *WARM_UP_PAIR, zone, args.mode, "time")
    plan(robot, *WARM_UP_PAIR, zone, args.mode, "energy", duration_s=1.5 * warm_up.duration_s)
    print(f"warm-up (compiles the stages): {time.process_time() - started:.2f} s CPU")

    moves = [(f"{a}→{b}", np.array(POINTS[a]), np.array(POINTS[b])) for a, b in itertools.pairwise(CYCLE)]
    fronts, per_move = [], []
    started = time.process_time()
    for name, start, goal in moves:
        move_started = time.process_time()
        front = energy_time_front(robot, start, goal, zone, args.mode,
                                  front=FrontOptions(points=args.points, recheck=args.recheck), options=options,
                                  on_point=lambda i, n, name=name: print(f"  {name}: point {i}/{n}", end="\r",
                                                                         flush=True))
        per_move.append(time.process_time() - move_started)
        fronts.append(front)
        print(f"{name}: T_min {front.minimum_duration_s:.4f} s, E {front.points[0].energy_J:.4f} → "
              f"{front.points[-1].energy_J:.4f} J, knee at T = {front.points[front.knee_index].duration_s:.4f} s, "
              f"{per_move[-1]:.2f} s CPU")
    total = time.process_time() - started
    points = [p for f in fronts for p in f.points]
    point_s = sum(p.cpu_time_s for p in points)
    recheck_s = sum(p.cold_cpu_time_s or 0.0 for p in points)
    print(f"\nfronts of the {len(moves)}-move cycle, {args.points} points each ({args.mode}): {total:.2f} s CPU "
          f"(target ≤ {TARGET_S:g} s: {'met' if total <= TARGET_S else 'NOT met'})")
    print(f"  time-optimal plans {total - point_s - recheck_s:.2f} s, points {point_s:.2f} s "
          f"({point_s / len(points):.3f} s a point, {point_s / len(points) / total:.1%} of the total each), "
          f"re-checks {recheck_s:.2f} s")
    print(f"  iterations a point: {np.mean([p.iterations for p in points]):.1f} (warm), kept a cold plan at "
          f"{sum(not p.warm for p in points)} of {len(points)} points, solved again from the held neighbour at "
          f"{sum(p.held_energy_J is not None for p in points)} (kept at {sum(p.held for p in points)})")

    started = time.process_time()
    cold_energies, cold_iterations = [], []
    for (_, start, goal), front in zip(moves, fronts):
        for point in front.points:
            cold = plan(robot, start, goal, zone, args.mode, "energy", duration_s=point.duration_s, options=options)
            cold_energies.append(plan_energy_J(cold, options))
            cold_iterations.append(cold.iterations)
    cold_s = time.process_time() - started
    warm_energies = np.array([p.warm_energy_J if p.warm_energy_J is not None else np.nan for p in points])
    difference = (warm_energies - np.array(cold_energies)) / np.array(cold_energies)
    kept = (np.array([p.energy_J for p in points]) - np.array(cold_energies)) / np.array(cold_energies)
    print(f"\nbaseline: {len(points)} cold plans at the same durations: {cold_s:.2f} s CPU, "
          f"{np.mean(cold_iterations):.1f} iterations a plan")
    print(f"  warm continuation ÷ cold (the points): {point_s / cold_s:.3f}; whole fronts ÷ cold: {total / cold_s:.3f}")
    print(f"  first warm solve − cold energy: {np.nanmin(difference):+.2%} … {np.nanmax(difference):+.2%} "
          f"(warm lower at {int(np.sum(difference < 0))} of {len(points)}); the front's point − cold: "
          f"{kept.min():+.2%} … {kept.max():+.2%} (lower at {int(np.sum(kept < 0))})")

    minimum = sum(f.minimum_duration_s for f in fronts)
    longest = sum(f.hull[0][-1] for f in fronts)
    takt = minimum + DWELL_S + args.takt_share * (longest - minimum)
    print(f"\ntakt {takt:.4f} s (Σ T_min {minimum:.4f} s + dwell {DWELL_S:g} s + {args.takt_share:g} of the range):")
    for split in (split_takt(fronts, DWELL_S, takt), speed_override_split(fronts, DWELL_S, takt),
                  time_optimal_wait_split(fronts, DWELL_S, takt)):
        durations = ", ".join(f"{T:.3f}" for T in split.durations_s)
        print(f"  {split.strategy:<18} T = [{durations}] s, idle {split.idle_s:.3f} s, "
              f"predicted {split.predicted_energy_J:.4f} J")


if __name__ == "__main__":
    main()
