"""What the thinning of a planned path changes: TOPPRA on the smoothed path against the spline through every waypoint.

    python scripts/examples/smoothed_paths.py [--gridpoints 4000]

Shows the step between a plan and its TOPPRA law. The TOPPRA laws of the study do not follow
the planner's dense samples exactly: waypoints closer than 1 % of the path's length are
dropped and a spline joins the rest (docs/laws.md), so a law is time-optimal on that smoothed
path, not on the planned one. For each mode planned between rpr3's default endpoints
(``zonetraj.study.default_endpoints``) this prints how many waypoints the smoothed path keeps, how far the dropped
ones lie from it (``law.info["waypoint_distance"]``), and TOPPRA's minimum time, margin 0 on a
fine grid, along the smoothed path and along the spline through every waypoint. About 10 s with a
warm compile cache.
"""

from __future__ import annotations

import argparse
import logging
import sys

from zonetraj import analyze, compare_modes, load_robot
from zonetraj.laws import interpolate_path, toppra_timing
from zonetraj.study import StudyOptions, default_endpoints


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gridpoints", type=int, default=4000, help="TOPPRA's grid on both paths")
    args = parser.parse_args()

    # 1. One pair of the study: the default zone, endpoints and duration, every mode planned
    #    for minimum energy (TOPPRA laws of these plans use the smoothed paths).
    robot = load_robot("rpr3")
    zone = analyze(robot).zone
    start, goal = default_endpoints(robot, zone)
    logging.basicConfig(level=logging.INFO, format="%(message)s")  # compare_modes logs each stage
    comparison = compare_modes(robot, zone, start, goal, options=StudyOptions(timings=(), replay=False))

    print(f"{'mode':<9}{'waypoints':>10}{'kept':>6}{'distance':>10}{'smoothed s':>12}{'every point s':>15}"
          f"{'difference':>12}")
    for result in comparison.results:
        if result.plan is None:
            print(f"{result.mode:<9} failed: {result.failure.message}")
            continue
        # 2. The two paths through the plan's dense samples: thinned as the laws do (the zone
        #    kept only for `inside`, the one mode that promises it), and through every sample.
        waypoints, kept_zone = result.plan.path, zone if result.mode == "inside" else None
        smoothed = interpolate_path(robot, waypoints, kept_zone)
        faithful = interpolate_path(robot, waypoints, kept_zone, spacing_fraction=0.0)

        # 3. TOPPRA's minimum time along each under the study's limits, on the same fine grid
        #    and without the margin, so that only the path differs.
        durations = [toppra_timing(robot, path, comparison.limits, gridpoints=args.gridpoints, margin=0.0).duration_s
                     for path in (smoothed, faithful)]
        print(f"{result.mode:<9}{len(waypoints):>10}{len(smoothed.knots):>6}"
              f"{smoothed.waypoint_distance(waypoints):>10.1e}{durations[0]:>12.4f}{durations[1]:>15.4f}"
              f"{durations[0] / durations[1] - 1:>+12.2%}")
    print("(distance: the largest joint-space distance of a dropped waypoint from the smoothed path; difference: "
          "smoothed against every point)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
