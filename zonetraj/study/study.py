"""The many-pair study: every pair compared across the zone modes, as the rows of ``metrics.csv``.

Each :class:`~zonetraj.study.pairs.Pair` is one :func:`~zonetraj.study.comparison.compare_modes`
at its own duration T (DURATION_FACTOR × its straight line's shortest feasible T, unless one T
is given for all), with the same limits, transcription and timings. The rows are one per
pair × mode × timing, with the law's file path relative to the output folder; the summary and
the report are computed from these rows alone (:mod:`zonetraj.study.summary`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from zonetraj.laws.options import Timing
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning.options import SolverOptions, TranscriptionOptions
from zonetraj.planning.planner import default_intervals
from zonetraj.study.comparison import (DEFAULT_TIMINGS, DURATION_FACTOR, Comparison, Failure, compare_pair,
                                       comparison_stages)
from zonetraj.study.observer import Observers, StudyObserver
from zonetraj.study.pairs import Pair
from zonetraj.zones.zone import Zone

# The columns of metrics.csv, in order (docs/study.md). No wall times: the same inputs give the
# same file.
COLUMNS = ("pair", "mode", "timing", "law", "duration_s", "energy_J", "positive_work_J", "effort_integral",
           "peak_effort_fraction", "max_tracking_error", "saturation_fraction", "at_goal", "zone_time_fraction",
           "model_torque_error", "model_energy_J", "solver_status", "iterations", "notes", "failed_stage", "error")


def law_path(pair: str, mode: str, timing: str) -> str:
    """Where a law is written, relative to the study's folder."""
    return f"pairs/{pair}/{mode}/{timing}/law.csv"


@dataclass
class Study:
    """The study's inputs and one :class:`Comparison` per pair, in the pairs' order.

    Attributes:
        pairs_source: how the pairs were chosen, for the report ("drawn from seed 7", …).
        duration_s: the one T given for every pair, or None (each pair's own T).
    """

    robot: Robot
    zone: Zone
    pairs: list[Pair]
    comparisons: list[Comparison]
    timings: tuple[Timing, ...]
    transcription: TranscriptionOptions
    limits: Limits
    pairs_source: str
    duration_s: float | None = None

    def rows(self) -> list[dict[str, Any]]:
        """The rows of metrics.csv (:data:`COLUMNS`), pair by pair, mode by mode, timing by timing."""
        rows = []
        for pair, comparison in zip(self.pairs, self.comparisons):
            for row in comparison.rows():
                path = law_path(pair.name, row["mode"], row["timing"]) if row["duration_s"] is not None else None
                rows.append({name: {"pair": pair.name, "law": path}.get(name, row.get(name)) for name in COLUMNS})
        return rows

    @property
    def failures(self) -> list[tuple[str, str, Failure]]:
        """(pair, mode, failure) of every failed step."""
        return [(pair.name, result.mode, failure) for pair, comparison in zip(self.pairs, self.comparisons)
                for result in comparison.results for failure in result.failures]

    def settings(self) -> dict[str, Any]:
        """What was compared and how, JSON-ready (study.json's ``settings``)."""
        return {"robot": self.robot.name, "model_hash": self.robot.model_hash, "joints": self.robot.joint_names,
                "joint_types": list(self.robot.joint_types), "bounds": self.robot.bounds.tolist(),
                "zone": {"alpha": self.zone.alpha, "combine": self.zone.combine,
                         "joints": [self.robot.joint_names[j] for j in self.zone.joints],
                         "fraction": self.zone.fraction},
                "limits": self.limits.to_dict(), "pairs": len(self.pairs), "pairs_source": self.pairs_source,
                "duration": ({"given_s": self.duration_s} if self.duration_s is not None
                             else {"factor_of_shortest_straight_line": DURATION_FACTOR}),
                "durations_s": [None if np.isnan(c.duration_s) else c.duration_s for c in self.comparisons],
                "objective": "energy", "timings": list(self.timings),
                "representation": self.transcription.representation,
                "intervals": self.transcription.intervals or default_intervals(self.transcription.representation),
                "starts": [p.start.tolist() for p in self.pairs], "goals": [p.goal.tolist() for p in self.pairs]}


def run_study(robot: Robot, zone: Zone, pairs: list[Pair], *, pairs_source: str, duration_s: float | None = None,
              timings: tuple[Timing, ...] = DEFAULT_TIMINGS,
              transcription: TranscriptionOptions = TranscriptionOptions(), limits: Limits | None = None,
              observers: Sequence[StudyObserver] | None = None, ruckig_tolerance: float | None = None,
              solver: SolverOptions = SolverOptions()) -> Study:
    """Compare every mode on every pair (:func:`compare_modes` with replays), each at its own T
    (s; or ``duration_s`` for all). The ``observers`` (:mod:`zonetraj.study.observer`; default:
    one that logs each stage at INFO to ``zonetraj.study``) are told the number of stages, each
    stage of each pair and mode as it starts and ends (with its wall time) and the end;
    ``solver`` caps each IPOPT solve's time. Writes nothing
    (:func:`zonetraj.study.outputs.write_study` does)."""
    limits = limits or Limits.for_robot(robot)
    told = Observers(observers)
    comparisons = []
    with told.study(len(pairs) * comparison_stages(duration_s is None, timings, replay=True)):
        for pair in pairs:
            comparisons.append(compare_pair(robot, zone, np.asarray(pair.start), np.asarray(pair.goal),
                                            duration_s=duration_s, timings=timings, transcription=transcription,
                                            limits=limits, replay=True, observers=told.observers, pair=pair.name,
                                            ruckig_tolerance=ruckig_tolerance, solver=solver))
    return Study(robot=robot, zone=zone, pairs=list(pairs), comparisons=comparisons, timings=tuple(timings),
                 transcription=transcription, limits=limits, pairs_source=pairs_source, duration_s=duration_s)
