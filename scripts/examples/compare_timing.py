"""Durations of the NLP, TOPPRA and Ruckig motion laws on the same rpr3 paths, side by side.

For two minimum-time plans of the planner (``free`` and ``inside`` the zone), the NLP's own
duration is compared with TOPPRA (time-optimal on the plan's path, margin 0 and the default 1 %)
and Ruckig (jerk-limited, following the path) under the default limits; each law is checked
and drawn to OUT/<plan>_<method>.png.

Run: ``python scripts/examples/compare_timing.py [--out DIR]`` (about 10 s).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import zonetraj
from zonetraj._core.files import save_png
from zonetraj.laws.plots import law_figure

PLANS = {"free": ([0.5, -0.3, -1.0], [2.5, 0.3, 1.0]), "inside": ([0.5, -0.45, 0.0], [2.5, 0.45, 0.0])}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/compare_timing"), help="folder for the figures")
    args = parser.parse_args()
    robot = zonetraj.load_robot("rpr3")
    limits = zonetraj.Limits.for_robot(robot)
    zone = zonetraj.analyze(robot).zone
    print(f"{'plan':<8}{'start → goal':<40}{'NLP s':>8}{'TOPPRA m=0':>12}{'TOPPRA 1%':>11}{'Ruckig s':>10}"
          f"{'Ruckig dev':>12}{'in zone':>9}")
    for mode, (start, goal) in PLANS.items():
        print(f"planning {mode} …", file=sys.stderr, flush=True)
        result = zonetraj.plan(robot, np.array(start), np.array(goal), zone=zone, mode=mode, objective="time", limits=limits)
        law_zone = zone if mode == "inside" else None
        exact = zonetraj.toppra_law(robot, result.path, limits, zone=law_zone, margin=0.0)
        toppra = zonetraj.toppra_law(robot, result.path, limits, zone=law_zone)
        jerk_limited = zonetraj.ruckig_law(robot, result.path, limits, zone=law_zone)
        for name, law in (("toppra", toppra), ("ruckig", jerk_limited)):
            report = law.check(robot, limits, zone)
            failures = [f.name for f in report.failures() if f.name != "zone" or mode == "inside"]
            if failures:
                print(f"{mode} {name} law fails {failures}:\n{report.summary()}", file=sys.stderr)
                return 1
            save_png(law_figure(law, robot), args.out / f"{mode}_{name}.png")
        inside = all(bool(zone.contains(law.q).all()) for law in (toppra, jerk_limited))
        route = f"{np.round(start, 2).tolist()} → {np.round(goal, 2).tolist()}"
        print(f"{mode:<8}{route:<40}{result.duration_s:>8.3f}{exact.info['unrounded_duration']:>12.3f}"
              f"{toppra.info['unrounded_duration']:>11.3f}{jerk_limited.duration:>10.3f}"
              f"{jerk_limited.info['max_deviation']:>12.1e}{'yes' if inside else 'no':>9}")
    print(f"(TOPPRA m=0 / 1%: limits shrunk by 0 / 1 % for TOPPRA; Ruckig dev: largest joint-space distance "
          f"from the path; figures in {args.out}/)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
