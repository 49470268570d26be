"""zonetraj: motion laws for manipulators, planned inside the zones of their inertia parameters.

The method is Krakhmalev & Petreshin (2014): the Lagrange–Euler model built from 4×4 transforms
and pseudo-inertia matrices, the extrema of the moduli of its nonzero elements, and the zone of
joint space they mark. One package per pipeline stage, each importing only the ones before it:
``model`` ← ``zones`` ← ``planning`` ← ``laws`` ← ``replay`` ← ``study`` ← ``cli``. The names below are the
public API; each is imported on first use, so ``import zonetraj`` stays fast.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from zonetraj._core.lazy import lazy_exports

if TYPE_CHECKING:
    from zonetraj._core.files import save_png
    from zonetraj.errors import InputError, ModelError, SolverError, ZonetrajError
    from zonetraj.laws import MotionLaw, load_law, plan_law, ruckig_law, toppra_law, write_joint_trajectory
    from zonetraj.model import Limits, Robot, load_robot
    from zonetraj.planning import Plan, PlanOptions, plan
    from zonetraj.replay import InverseReplay, TrackingGains, TrackReplay, assert_replays, inverse_replay, track_replay
    from zonetraj.study import Comparison, Study, StudyOptions, compare_modes, run_study
    from zonetraj.zones import Zone, ZoneAnalysis, ZoneLike, ZoneOptions, analyze, load_zone

# Written out for linters, type checkers and ``import *`` (each is also imported above for them);
# tests/core/test_package.py checks that it names exactly the lazy exports below.
__all__ = ["Comparison", "InputError", "InverseReplay", "Limits", "ModelError", "MotionLaw", "Plan", "PlanOptions",
           "Robot", "SolverError", "Study", "StudyOptions", "TrackReplay", "TrackingGains", "Zone", "ZoneAnalysis",
           "ZoneLike", "ZoneOptions", "ZonetrajError", "analyze", "assert_replays", "compare_modes", "inverse_replay",
           "load_law", "load_robot", "load_zone", "plan", "plan_law", "ruckig_law", "run_study", "save_png",
           "toppra_law", "track_replay", "write_joint_trajectory"]
__getattr__, __dir__ = lazy_exports(__name__, {
    "zonetraj.errors": ("InputError", "ModelError", "SolverError", "ZonetrajError"),
    "zonetraj.model": ("Limits", "Robot", "load_robot"),
    "zonetraj.zones": ("Zone", "ZoneAnalysis", "ZoneLike", "ZoneOptions", "analyze", "load_zone"),
    "zonetraj.planning": ("Plan", "PlanOptions", "plan"),
    "zonetraj.laws": ("MotionLaw", "load_law", "plan_law", "ruckig_law", "toppra_law", "write_joint_trajectory"),
    "zonetraj.replay": ("InverseReplay", "TrackReplay", "TrackingGains", "assert_replays", "inverse_replay",
                        "track_replay"),
    "zonetraj.study": ("Comparison", "Study", "StudyOptions", "compare_modes", "run_study"),
    "zonetraj._core.files": ("save_png",),  # writes the plots modules' figures atomically
})[1:]
