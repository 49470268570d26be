"""MuJoCo replay of motion laws, headless: ``inverse_replay`` (``mj_inverse`` at every sample:
does MuJoCo agree on the effort?) and ``track_replay`` (``mj_step`` under feed-forward plus
feedback through the model's actuators: does the arm follow, within its force ranges?), their
metrics from MuJoCo's numbers, and ``assert_replays`` for test suites. Files:
:mod:`zonetraj.replay.outputs`; figures: :mod:`zonetraj.replay.plots` (import matplotlib)."""

from zonetraj.replay.asserts import assert_replays
from zonetraj.replay.engine import REPLAY_FRICTIONS, Actuation, ReplayFriction, replay_model
from zonetraj.replay.inverse import inverse_replay
from zonetraj.replay.metrics import ReplayMetrics
from zonetraj.replay.resample import resample_law
from zonetraj.replay.results import (
    DEFAULT_GOAL_TOLERANCE,
    DEFAULT_REST_TOLERANCE,
    DEFAULT_TORQUE_TOLERANCE,
    DEFAULT_TRACK_TOLERANCE,
    REPLAY_MODES,
    InverseReplay,
    ReplayMode,
    ReplaySeries,
    TrackReplay,
)
from zonetraj.replay.track import CONTROLLERS, Controller, TrackingGains, track_replay

__all__ = ["CONTROLLERS", "DEFAULT_GOAL_TOLERANCE", "DEFAULT_REST_TOLERANCE", "DEFAULT_TORQUE_TOLERANCE",
           "DEFAULT_TRACK_TOLERANCE", "REPLAY_FRICTIONS", "REPLAY_MODES", "Actuation", "Controller", "InverseReplay",
           "ReplayFriction", "ReplayMetrics", "ReplayMode", "ReplaySeries", "TrackReplay", "TrackingGains",
           "assert_replays", "inverse_replay", "replay_model", "resample_law", "track_replay"]
