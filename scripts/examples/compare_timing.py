"""Durations of the NLP, TOPPRA and Ruckig motion laws on the same rpr3 paths, side by side.

    python scripts/examples/compare_timing.py [--out DIR]

Shows the last stages of the pipeline: a plan's path retimed into motion laws a controller can
run. For two minimum-time plans of the planner (``free`` and ``inside`` the zone), the NLP's own
duration is compared with TOPPRA (time-optimal on the plan's smoothed path, margin 0 and the
default 1 %) and Ruckig (jerk-limited, following the path) under the default limits; each law
is checked and drawn to DIR/<plan>_<method>.png (default DIR: out/compare_timing). About 10 s.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from zonetraj import Limits, PlanOptions, analyze, load_robot, plan, ruckig_law, save_png, toppra_law
from zonetraj.laws.plots import law_figure

PLANS = {"free": ([0.5, -0.3, -1.0], [2.5, 0.3, 1.0]), "inside": ([0.5, -0.45, 0.0], [2.5, 0.45, 0.0])}  # start, goal


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/compare_timing"), help="folder for the figures")
    args = parser.parse_args()

    # 1. The arm, its default limits (velocity, acceleration, jerk, effort) and its zone.
    robot = load_robot("rpr3")
    limits = Limits.for_robot(robot)
    zone = analyze(robot).zone

    print(f"{'plan':<8}{'start → goal':<40}{'NLP s':>8}{'TOPPRA m=0':>12}{'TOPPRA 1%':>11}{'Ruckig s':>10}"
          f"{'Ruckig dev':>12}{'in zone':>9}")
    for mode, (start, goal) in PLANS.items():
        # 2. The minimum-time plan in this mode, under the same limits the laws will keep.
        print(f"planning {mode} …", file=sys.stderr, flush=True)
        result = plan(robot, start, goal, zone=zone, mode=mode, objective="time", options=PlanOptions(limits=limits))

        # 3. Its path (the plan's dense samples of q) retimed at the default 1 ms period: by TOPPRA,
        #    time-optimal with the limits shrunk by 0 and by its default 1 %, and by Ruckig,
        #    jerk-limited. Given a zone, a law keeps its interpolated path inside: only for inside.
        law_zone = zone if mode == "inside" else None
        exact = toppra_law(robot, result.path, limits, zone=law_zone, margin=0.0)
        toppra = toppra_law(robot, result.path, limits, zone=law_zone)
        jerk_limited = ruckig_law(robot, result.path, limits, zone=law_zone)

        # 4. Check each law as a controller would receive it (joint ranges, limits, q̇ and q̈
        #    consistent with q, τ = inverse dynamics, and the zone when given), then draw it.
        for name, law in (("toppra", toppra), ("ruckig", jerk_limited)):
            report = law.check(robot, limits, law_zone)
            if not report.ok:
                print(f"{mode} {name} law fails {[f.name for f in report.failures()]}:\n{report.summary()}",
                      file=sys.stderr)
                return 1
            save_png(law_figure(law, robot), args.out / f"{mode}_{name}.png")

        # 5. The row: durations before rounding up to whole periods, Ruckig's largest distance
        #    from the path, and whether both laws stay in the zone (the free one need not).
        inside = zone.contains_path(toppra.q) and zone.contains_path(jerk_limited.q)
        route = f"{np.round(start, 2).tolist()} → {np.round(goal, 2).tolist()}"
        print(f"{mode:<8}{route:<40}{result.duration_s:>8.3f}{exact.info['unrounded_duration']:>12.3f}"
              f"{toppra.info['unrounded_duration']:>11.3f}{jerk_limited.duration_s:>10.3f}"
              f"{jerk_limited.info['max_deviation']:>12.1e}{'yes' if inside else 'no':>9}")
    print(f"(TOPPRA m=0 / 1%: limits shrunk by 0 / 1 % for TOPPRA; Ruckig dev: largest joint-space distance "
          f"from the path; figures in {args.out}/)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
