"""``zonetraj plan MODEL --zone DIR/zone.json --start Q --goal Q [--mode M] [--objective O]
[--duration T | --free-time] [--intervals N] --out DIR``: a planned motion, written to
DIR/plan.json, DIR/path.csv and DIR/plan.png. Endpoints may instead be tool positions:
``--start-xyz x,y,z`` / ``--goal-xyz x,y,z`` with ``--site NAME`` (a site or body).

Without --duration or --free-time, T is the study's (2× the shortest T at which the straight
line start → goal keeps the limits) for the objectives that need a fixed T, and free for
``time`` and ``time_energy``. The flags the planner would refuse are checked here first, so the
message names the flag. With ``--timing``, its law too; a law that fails leaves the plan
written, says why, and exits 1."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from zonetraj._core.files import check_output_folder, output_folder
from zonetraj.cli.args import (
    add_limits,
    add_model,
    add_ruckig_tolerance,
    add_solve_caps,
    add_transcription,
    duration,
    limits_of,
    parse_configuration,
    parse_vector,
    positive_float,
    robot_of,
    solver_options,
    transcription_of,
)
from zonetraj.errors import InputError, SolverError
from zonetraj.laws import TIMINGS
from zonetraj.laws.outputs import write_law
from zonetraj.model import Robot, solve_ik
from zonetraj.planning import (
    MODES,
    NEEDS_DURATION,
    OBJECTIVES,
    ZONE_MODES,
    ObjectiveOptions,
    PlanOptions,
    ZoneModeOptions,
    plan,
)
from zonetraj.planning.outputs import PLAN_FILE, write_plan, write_timings
from zonetraj.zones import Zone, load_zone_analysis, prefer_in_zone


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_model(parser)
    parser.add_argument("--zone", type=Path, help="zone.json from `zonetraj analyze` (needed for inside/outside)")
    parser.add_argument("--start", help="start configuration q1,…,qn (rad or m)")
    parser.add_argument("--goal", help="goal configuration q1,…,qn (rad or m)")
    parser.add_argument("--start-xyz", help="start as a position x,y,z (m) of --site")
    parser.add_argument("--goal-xyz", help="goal as a position x,y,z (m) of --site")
    parser.add_argument("--site", help="site or body whose position --start-xyz/--goal-xyz give")
    parser.add_argument("--mode", choices=MODES, default="inside", help="zone mode (default inside)")
    parser.add_argument("--objective", choices=OBJECTIVES, default="energy", help="objective (default energy)")
    timing = parser.add_mutually_exclusive_group()
    timing.add_argument("--duration", type=duration,
                        help="final time T, s (default: the study's, 2× the shortest T at which the straight line "
                             "start → goal keeps the limits)")
    timing.add_argument("--free-time", action="store_true", help="optimize the final time")
    add_transcription(parser)
    add_solve_caps(parser)
    parser.add_argument("--energy-weight", type=positive_float, default=ObjectiveOptions.energy_weight,
                        help="w of time_energy: T + w·E (s/J)")
    parser.add_argument("--project-endpoints", action="store_true",
                        help="inside mode: move endpoints outside the zone to the nearest zone point")
    add_limits(parser, "of the motion")
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    # The plan's path timed for a controller: DIR/law.csv + law.json + law.png.
    parser.add_argument("--timing", choices=TIMINGS,
                        help="also write the motion law at 1 ms: toppra (time-optimal on the smoothed path), "
                             "ruckig (jerk-limited) or nlp (the planner's own time law)")
    add_ruckig_tolerance(parser)
    parser.set_defaults(handler=handle)


def _endpoint(args: argparse.Namespace, robot: Robot, which: str, zone: Zone | None) -> np.ndarray:
    joint_text, xyz_text = getattr(args, which), getattr(args, f"{which}_xyz")
    if (joint_text is None) == (xyz_text is None):
        raise InputError(f"give exactly one of --{which} (joint values) and --{which}-xyz (a position)")
    if joint_text is not None:
        return parse_configuration(joint_text, robot, f"--{which}")
    if not args.site:
        raise InputError(f"--{which}-xyz needs --site NAME (a site or body of {robot.name})")
    result = solve_ik(robot, parse_vector(xyz_text, f"--{which}-xyz"), args.site)
    if zone is not None:
        result = prefer_in_zone(result, zone)
    print(f"plan: {which} {xyz_text} -> q = {np.round(result.q, 6).tolist()} ({result.reason})", file=sys.stderr)
    return result.q


def _check_flags(args: argparse.Namespace) -> None:
    """InputError naming the flags for combinations the planner refuses (its messages name its
    Python arguments)."""
    if args.mode in ZONE_MODES and not args.zone:
        raise InputError(f"--mode {args.mode} needs a zone: give --zone DIR/zone.json (from `zonetraj analyze "
                         f"{args.model} --out DIR`), or use --mode free or --mode naive")
    if args.mode == "line" and args.representation != "bspline":
        raise InputError("--mode line holds the B-spline's control points on the straight segment: use "
                         "--representation bspline (the default)")
    if args.objective == "time" and args.duration is not None:
        raise InputError("--objective time optimizes the duration: drop --duration")
    if args.free_time and args.objective in NEEDS_DURATION and args.mode != "naive":
        raise InputError(f"--objective {args.objective} needs a fixed duration (it falls towards 0 as T grows): drop "
                         "--free-time (T then follows the study's rule) or give --duration T, or use --objective time "
                         "or time_energy")


def handle(args: argparse.Namespace) -> int:
    # Every argument, file and --out is checked before the solve, so bad input writes nothing.
    _check_flags(args)
    robot = robot_of(args)
    check_output_folder(args.out, "--out", PLAN_FILE)
    zone = None
    if args.zone:
        analysis = load_zone_analysis(args.zone)
        if analysis.robot_hash != robot.model_hash:
            raise InputError(f"{args.zone} was analyzed for model {analysis.model_path} (sha256 "
                             f"{analysis.robot_hash[:12]}), not {robot.path} (sha256 {robot.model_hash[:12]}): "
                             f"run `zonetraj analyze {args.model} --out DIR` and pass DIR/zone.json")
        zone = analysis.zone
    limits = limits_of(args, robot)
    start = _endpoint(args, robot, "start", zone)
    goal = _endpoint(args, robot, "goal", zone)
    duration_s = args.duration
    if duration_s is None and not args.free_time and args.objective in NEEDS_DURATION:
        from zonetraj.study import DURATION_FACTOR, pair_duration  # imports the laws: only when needed

        duration_s = pair_duration(robot, start, goal, limits)
        print(f"plan: T = {duration_s:.6g} s, the study's rule ({DURATION_FACTOR:g}× the shortest T at which the "
              "straight line keeps the limits; --duration T sets it)", file=sys.stderr)
    transcription = transcription_of(args)
    # Timing (toppra) loads only now, after every argument was checked.
    from zonetraj.laws import plan_law

    print(f"plan: {args.mode} / {args.objective}, {transcription.representation} …", file=sys.stderr, flush=True)
    options = PlanOptions(limits=limits, objective_options=ObjectiveOptions(energy_weight=args.energy_weight),
                          zone_options=ZoneModeOptions(project_endpoints=args.project_endpoints),
                          transcription=transcription, solver=solver_options(args))
    with output_folder(args.out, "--out", PLAN_FILE) as out:
        result = plan(robot, start, goal, zone=zone, mode=args.mode, objective=args.objective,
                      duration_s=duration_s, options=options)
        written = write_plan(result, robot, zone, out)
        law_failure = None
        if args.timing:
            progress = lambda message: print(f"plan: {message}", file=sys.stderr, flush=True)
            try:
                law = plan_law(robot, result, args.timing, zone=zone, progress=progress,
                               ruckig_tolerance=args.ruckig_tolerance)
            except SolverError as exc:  # the plan succeeded: it is written all the same
                law_failure = f"the {args.timing} law failed, none written: {exc}"
            else:
                written += write_law(law, robot, out)
                print(f"{args.timing} law: {law.duration_s:.4g} s at {law.dt * 1e3:.3g} ms, all checks passed")
        written.append(write_timings(result, out))
    for note in result.notes:
        print(f"plan: {note}", file=sys.stderr)
    print(f"{result.mode} / {result.objective}: T = {result.duration_s:.4g} s, objective {result.objective_value:.6g}, "
          f"energy {result.energy_J:.6g} J, {result.solver_status} in {result.iterations} iterations "
          f"({result.wall_time_s:.3g} s), max violation {result.max_violation:.2g}")
    print("wrote " + ", ".join(str(args.out / path.relative_to(out)) for path in written))
    if law_failure is not None:
        print(f"zonetraj: {law_failure}", file=sys.stderr)
        return 1
    return 0
