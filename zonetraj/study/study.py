"""The many-pair study: every pair compared across the zone modes, as the rows of ``metrics.csv``.

Each :class:`~zonetraj.study.pairs.Pair` is one :func:`~zonetraj.study.comparison.compare_modes`
at its own duration T (the duration factor × its straight line's shortest feasible T, unless one
T is given for all), with the same :class:`~zonetraj.study.options.StudyOptions`. The rows are one per
pair × mode × timing, with the law's file path relative to the output folder; the summary and
the report are computed from these rows alone (:mod:`zonetraj.study.summary`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.energy import motor_data_of
from zonetraj.model.robot import Robot
from zonetraj.planning.planner import default_intervals
from zonetraj.study._arguments import configuration, robot_and_zone, study_options
from zonetraj.study.comparison import ENERGY_COLUMNS, Comparison, Failure, compare_pair, comparison_stages
from zonetraj.study.controls import ControlPairs
from zonetraj.study.observer import Observers, StudyObserver
from zonetraj.study.options import StudyOptions
from zonetraj.study.pairs import Pair
from zonetraj.zones.controls import ZONE, ControlRegion, share_in
from zonetraj.zones.zone import Zone

# The columns of metrics.csv, in order (docs/study.md). No wall times: the same inputs give the
# same file.
COLUMNS = ("region", "pair", "mode", "timing", "law", "duration_s", "energy_J", "positive_work_J", "effort_integral",
           "peak_effort_fraction", "max_tracking_error", "saturation_fraction", "at_goal", "zone_time_fraction",
           "model_torque_error", "model_energy_J", "solver_status", "iterations", "notes", "failed_stage", "error",
           *ENERGY_COLUMNS)


def law_path(pair: str, mode: str, timing: str, region: str = ZONE) -> str:
    """Where a law is written, relative to the study's folder (a control's under regions/<name>/)."""
    return ("" if region == ZONE else f"regions/{region}/") + f"pairs/{pair}/{mode}/{timing}/law.csv"


@dataclass
class Study:
    """The study's inputs and one :class:`Comparison` per pair, in the pairs' order.

    Attributes:
        options: the settings every pair was compared with, their limits given (the robot's
            where the caller gave none).
        pairs_source: how the pairs were chosen, for the report ("drawn from seed 7", …).
        region: the control region the study ran in (``zone`` is then its region), None for the zone.
        controls: the same study in each control region (:mod:`zonetraj.study.controls`).
    """

    robot: Robot
    zone: Zone
    pairs: list[Pair]
    comparisons: list[Comparison]
    options: StudyOptions
    pairs_source: str
    region: ControlRegion | None = None
    controls: list[Study] = field(default_factory=list)

    @property
    def region_name(self) -> str:
        """``zone``, or the control region's name."""
        return ZONE if self.region is None else self.region.name

    def rows(self) -> list[dict[str, Any]]:
        """The rows of metrics.csv (:data:`COLUMNS`), pair by pair, mode by mode, timing by timing,
        then each control's."""
        rows, region = [], self.region_name
        for pair, comparison in zip(self.pairs, self.comparisons):
            for row in comparison.rows():
                path = (law_path(pair.name, row["mode"], row["timing"], region) if row["duration_s"] is not None
                        else None)
                given = {"region": region, "pair": pair.name, "law": path}
                rows.append({name: given.get(name, row.get(name)) for name in COLUMNS})
        return rows + [row for control in self.controls for row in control.rows()]

    @property
    def failures(self) -> list[tuple[str, str, Failure]]:
        """(pair, mode, failure) of every failed step, the controls' pairs named region/pair."""
        prefix = "" if self.region is None else f"{self.region.name}/"
        return [(prefix + pair.name, result.mode, failure) for pair, comparison in zip(self.pairs, self.comparisons)
                for result in comparison.results for failure in result.failures] + [
            failure for control in self.controls for failure in control.failures]

    def settings(self) -> dict[str, Any]:
        """What was compared and how, JSON-ready (study.json's ``settings``)."""
        options, transcription = self.options, self.options.transcription
        return {"robot": self.robot.name, "model_hash": self.robot.model_hash, "joints": self.robot.joint_names,
                "joint_types": list(self.robot.joint_types), "bounds": self.robot.bounds.tolist(),
                "zone": {"alpha": self.zone.alpha, "combine": self.zone.combine,
                         "joints": [self.robot.joint_names[j] for j in self.zone.joints],
                         "fraction": self.zone.fraction},
                "limits": options.limits_of(self.robot).to_dict(), "pairs": len(self.pairs),
                "pairs_source": self.pairs_source,
                "duration": ({"given_s": options.duration_s} if options.duration_s is not None
                             else {"factor_of_shortest_straight_line": options.duration_factor}),
                "durations_s": [None if np.isnan(c.duration_s) else c.duration_s for c in self.comparisons],
                "objective": "energy", "timings": list(options.timings),
                "representation": transcription.representation,
                "intervals": transcription.intervals or default_intervals(transcription.representation),
                "starts": [p.start.tolist() for p in self.pairs], "goals": [p.goal.tolist() for p in self.pairs],
                "motor_data": None if (motors := motor_data_of(self.robot)) is None else {
                    "source": motors.source, "regeneration": motors.regeneration},
                "controls": [control.control_settings(self.zone) for control in self.controls]}


    def control_settings(self, zone: Zone) -> dict[str, Any]:
        """A control study's region and pairs, JSON-ready (an entry of study.json's ``controls``)."""
        region = self.region_name
        return {"region": region, "built": "" if self.region is None else self.region.built,
                "alpha": self.zone.alpha, "combine": self.zone.combine, "complement": self.zone.complement,
                "fraction": self.zone.fraction, "in_zone": share_in(self.zone, zone), "pairs": len(self.pairs),
                "pairs_source": self.pairs_source,
                "durations_s": [None if np.isnan(c.duration_s) else c.duration_s for c in self.comparisons],
                "starts": [p.start.tolist() for p in self.pairs], "goals": [p.goal.tolist() for p in self.pairs]}


def run_study(robot: Robot, zone: Zone, pairs: list[Pair], *, pairs_source: str,
              options: StudyOptions = StudyOptions(), observers: Sequence[StudyObserver] | None = None,
              controls: Sequence[ControlPairs] = ()) -> Study:
    """Compare every mode on every pair (:func:`compare_modes` with replays), each at its own T
    (s; or ``options.duration_s`` for all). The ``observers`` (:mod:`zonetraj.study.observer`;
    default: one that logs each stage at INFO to ``zonetraj.study``) are told the number of
    stages, each stage of each pair and mode as it starts and ends (with its wall time) and the
    end. Writes nothing (:func:`zonetraj.study.outputs.write_study` does). The same for each of
    ``controls`` (a control region with its own pairs; its stages named region/pair), as the
    result's ``controls``.

    Raises:
        InputError: an argument is not of its documented type and shape (every pair's
            endpoints finite and within the joint box), before any work; or ``options.replay``
            is False (the study's rows are the replays' figures).
    """
    robot_and_zone(robot, zone)
    study_options(robot, options)
    checks.instance(pairs_source, str, "pairs_source", "say in words how the pairs were chosen")
    for k, control in enumerate(controls):
        checks.instance(control, ControlPairs, f"controls[{k}]", "draw them with zonetraj.study.draw_control_pairs")
    for label, drawn in [("pairs", pairs), *((f"controls[{k}].pairs", c.pairs) for k, c in enumerate(controls))]:
        checks.instance(drawn, (list, tuple), label, "a list of zonetraj.study.Pair")
        for k, pair in enumerate(drawn):
            checks.instance(pair, Pair, f"{label}[{k}]", "Pair(name, start, goal)")
            configuration(robot, pair.start, f"{label}[{k}].start")
            configuration(robot, pair.goal, f"{label}[{k}].goal")
    if not options.replay:
        raise InputError("run_study replays every law (its rows are the replays' figures): give replay=True, or "
                         "call compare_modes for plans and laws without replays")
    options = dataclasses.replace(options, limits=options.limits_of(robot))
    told = Observers(observers)
    regions = [(None, zone, list(pairs), pairs_source), *((c.region, c.region.zone, c.pairs, c.source)
                                                           for c in controls)]
    studies = []
    with told.study(sum(len(drawn) for _, _, drawn, _ in regions) * comparison_stages(options)):
        for region, where, drawn, source in regions:
            prefix = "" if region is None else f"{region.name}/"
            comparisons = [compare_pair(robot, where, pair.start, pair.goal, options=options,
                                        observers=told.observers, pair=prefix + pair.name) for pair in drawn]
            studies.append(Study(robot=robot, zone=where, pairs=drawn, comparisons=comparisons, options=options,
                                 pairs_source=source, region=region))
    studies[0].controls = studies[1:]
    return studies[0]
