"""``assert_replays``: a motion law's replay in MuJoCo as an assertion for users' test suites."""

from __future__ import annotations

from pathlib import Path

from zonetraj.laws.law import MotionLaw
from zonetraj.model.loading import load_robot
from zonetraj.model.robot import Robot
from zonetraj.replay.inverse import inverse_replay
from zonetraj.replay.results import DEFAULT_TORQUE_TOLERANCE
from zonetraj.replay.track import TrackingGains, track_replay


def assert_replays(model: Robot | str | Path, law: MotionLaw, *, torque_tolerance: float = DEFAULT_TORQUE_TOLERANCE,
                   track_tolerance: float | None = None, gains: TrackingGains = TrackingGains(),
                   timestep_s: float | None = None) -> None:
    """Raise AssertionError unless ``law`` replays on ``model`` (a Robot, an MJCF path or a
    built-in name) within the tolerances; headless, no GL.

    - inverse replay: MuJoCo's ``mj_inverse`` effort within ``torque_tolerance`` of each joint's
      effort limit (1 N·m or N where unlimited) of the law's τ at every sample;
    - track replay, when ``track_tolerance`` (rad or m) is given: the simulated arm (``gains``,
      ``timestep_s`` as :func:`~zonetraj.replay.track.track_replay`) stays within track_tolerance of
      the law, its actuators never saturate, and it ends at the goal at rest.

    The message has one line per failure, each naming the worst sample's time and the joint.
    """
    robot = model if isinstance(model, Robot) else load_robot(model)
    failures = inverse_replay(robot, law).failures(torque_tolerance)
    if track_tolerance is not None:
        failures += track_replay(robot, law, gains, timestep_s=timestep_s).failures(track_tolerance)
    if failures:
        raise AssertionError(f"the {law.method} law does not replay on {robot.name}:\n" + "\n".join(failures))
