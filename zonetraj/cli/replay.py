"""``zonetraj replay MODEL law.csv [--mode inverse|track] [--zone zone.json] [--out DIR]``: replay
a motion law in MuJoCo on the arm's own MJCF, headless, and write DIR/replay.json, replay.csv
and replay.png.

Exit status: 0 when the replay is within its tolerances (``--torque-rtol`` for inverse,
``--track-tol`` with saturation and the goal for track), 1 when not (each failure printed with
its time and joint), 2 for bad input.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from zonetraj._core.files import output_folder
from zonetraj.cli.args import add_law_arguments, parse_vector, positive_float, robot_of
from zonetraj.errors import InputError
from zonetraj.laws import load_law
from zonetraj.model import Robot
from zonetraj.replay import (
    CONTROLLERS,
    DEFAULT_TORQUE_TOLERANCE,
    DEFAULT_TRACK_TOLERANCE,
    REPLAY_MODES,
    InverseReplay,
    TrackingGains,
    TrackReplay,
    inverse_replay,
    replay_model,
    track_replay,
)
from zonetraj.replay.outputs import write_replay
from zonetraj.replay.track import track_steps
from zonetraj.zones import load_zone


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_law_arguments(parser)
    parser.add_argument("--mode", choices=REPLAY_MODES, default="inverse",
                        help="inverse: mj_inverse at every sample; track: mj_step under feed-forward + feedback "
                             "(default inverse)")
    parser.add_argument("--zone", type=Path, help="zone.json from `zonetraj analyze`: report the time in the zone")
    parser.add_argument("--out", type=Path, default=Path("zonetraj-replay"),
                        help="output directory (default zonetraj-replay)")
    parser.add_argument("--torque-rtol", type=positive_float, default=DEFAULT_TORQUE_TOLERANCE,
                        help="inverse: largest |τ_MuJoCo − τ_law| as a share of the effort limit "
                             f"(default {DEFAULT_TORQUE_TOLERANCE:g})")
    parser.add_argument("--track-tol", type=positive_float, default=DEFAULT_TRACK_TOLERANCE,
                        help=f"track: largest tracking error, rad or m (default {DEFAULT_TRACK_TOLERANCE:g})")
    parser.add_argument("--controller", choices=CONTROLLERS, default=TrackingGains.controller,
                        help=f"track: the feedback (default {TrackingGains.controller})")
    parser.add_argument("--bandwidth", type=positive_float, default=TrackingGains.bandwidth_hz,
                        help=f"track: the feedback's bandwidth, Hz (default {TrackingGains.bandwidth_hz:g})")
    parser.add_argument("--kp", help="track: position gains, one value or one per joint (replace the bandwidth's)")
    parser.add_argument("--kd", help="track: velocity gains, one value or one per joint")
    parser.add_argument("--timestep", type=positive_float, help="track: simulation timestep, s (default: the model's)")
    parser.set_defaults(handler=handle)


def _gains(args: argparse.Namespace, robot: Robot) -> TrackingGains:
    def vector(text: str | None, what: str) -> np.ndarray | None:
        if text is None:
            return None
        values = parse_vector(text, what)
        if values.size not in (1, robot.n):
            raise InputError(f"{what} has {values.size} values: give one, or one per joint ({robot.n})")
        return values

    return TrackingGains(controller=args.controller, bandwidth_hz=args.bandwidth, kp=vector(args.kp, "--kp"),
                         kd=vector(args.kd, "--kd"))


def summary(result: InverseReplay | TrackReplay) -> list[str]:
    """The printed report of a replay (the numbers of replay.json that judge it)."""
    metrics = result.metrics
    per_joint = lambda values, fmt="{:.4g}": ", ".join(
        f"{name} {fmt.format(v)}" for name, v in zip(result.joint_names, values))
    lines = [f"energy {metrics.energy_J:.4g} J, positive work {metrics.positive_work_J:.4g} J, "
             f"∫τᵀτ dt {metrics.effort_integral:.4g}",
             f"peak |τ| / limit: {per_joint(metrics.peak_effort_fraction, '{:.3f}')}"]
    if metrics.zone_time_fraction is not None:
        lines.append(f"in the zone {100 * metrics.zone_time_fraction:.1f} % of the time")
    if isinstance(result, InverseReplay):
        lines.insert(0, f"max |τ_MuJoCo − τ_law|: {per_joint(result.max_torque_error, '{:.3g}')} "
                        f"({result.max_torque_error_fraction:.3g} of the effort limit)")
    else:
        ending = "ended at the goal at rest" if result.at_goal else "did not end at the goal at rest"
        lines.insert(0, f"max tracking error: {per_joint(metrics.max_tracking_error, '{:.3g}')}; saturated "
                        f"{result.saturated_time_s:.4g} s; {ending}")
    return lines


def handle(args: argparse.Namespace) -> int:
    # Every argument, file and --out is checked before the replay, so bad input writes nothing.
    robot = robot_of(args)
    law = load_law(args.law, args.meta)
    zone = load_zone(args.zone) if args.zone is not None else None
    if zone is not None and zone.n != robot.n:
        raise InputError(f"{args.zone} is the zone of an arm with {zone.n} joints, {robot.name} has {robot.n}: "
                         f"give {robot.name}'s zone.json")
    gains = _gains(args, robot)
    if args.mode == "track":  # the step count bounded before --out is touched
        track_steps(law, float(replay_model(robot, args.timestep).opt.timestep))
    if law.model_hash != robot.model_hash:
        print(f"note: the law was made for model {law.model_hash[:12]}, replayed on {robot.name} "
              f"({robot.model_hash[:12]})")
    with output_folder(args.out, "--out", "replay.json") as out:
        result: InverseReplay | TrackReplay
        if args.mode == "inverse":
            result = inverse_replay(robot, law, zone)
            failures = result.failures(args.torque_rtol)
        else:
            result = track_replay(robot, law, gains, timestep_s=args.timestep, zone=zone)
            failures = result.failures(args.track_tol)
        print(f"{args.mode} replay of the {law.method} law ({law.n} joints, {law.t.size} samples, "
              f"{law.duration_s:.4f} s) on {robot.name} in MuJoCo")
        print("\n".join(summary(result)))
        paths = write_replay(result, out, extra={"law": str(args.law), "failures": failures})
    print(f"wrote {', '.join(str(args.out / path.relative_to(out)) for path in paths)}")
    print("\n".join(failures) if failures else "replay within its tolerances")
    return 1 if failures else 0
