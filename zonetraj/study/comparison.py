"""The comparison study: the same motion planned inside, free of, and outside the zone, and naive.

For one start/goal pair and one duration T, each mode is planned for minimum energy (the NLP at
fixed T, so energies compare like for like) and then retimed by a motion-law method (TOPPRA by
default, so durations compare the time-optimal traversal of each path under the same limits).
The free plan is the cheapest of its solves from the straight line and from the inside plan and
of the inside plan itself (free relaxes inside, so it should never cost more). A mode that fails
keeps its solver's report (:class:`Failure`) in the study instead of a result.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from zonetraj.errors import SolverError, ZonetrajError
from zonetraj.laws.from_plans import Timing, plan_law
from zonetraj.laws.law import MotionLaw
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning.options import MODES, Mode, TranscriptionOptions
from zonetraj.planning.planner import default_intervals, plan, shortest_naive_duration
from zonetraj.planning.result import Plan
from zonetraj.zones.placement import project_into_zone
from zonetraj.zones.zone import Zone

# The study's T is this multiple of the shortest T at which the straight line keeps the limits:
# slack enough for the longer inside/outside paths, tight enough that effort matters.
DURATION_FACTOR = 2.0
# Endpoints by default: the points at these fractions of every joint range, moved into the zone.
DEFAULT_ENDPOINT_FRACTIONS = (0.25, 0.75)
# How deep inside the zone (units of g) the default endpoints are put: twice the planner's
# default zone margin, so that they pass its endpoint check.
ENDPOINT_MARGIN = 1e-2

Progress = Callable[[str], None]


@dataclass(frozen=True)
class Failure:
    """Why a mode failed: the error's ``message`` and, for a solver, its report (fields of
    :class:`~zonetraj.errors.SolverError`; None where they do not apply)."""

    message: str
    solver: str | None = None
    status: str | None = None
    iterations: int | None = None
    violated: str | None = None

    @classmethod
    def of(cls, error: ZonetrajError) -> Failure:
        if isinstance(error, SolverError):
            return cls(str(error), error.solver, error.status, error.iterations, error.violated)
        return cls(str(error))

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass
class ModeResult:
    """One mode of the study: its plan and law, or the failure that stopped it (a failed law
    keeps the plan)."""

    mode: Mode
    plan: Plan | None = None
    law: MotionLaw | None = None
    failure: Failure | None = None

    @property
    def error(self) -> str | None:
        """The failure's message, None when the mode succeeded."""
        return None if self.failure is None else self.failure.message

    def row(self, limits: Limits) -> dict:
        """The figures compared across modes (None where the mode failed); the peak effort as a
        fraction of ``limits``' effort limits."""
        if self.plan is None:
            return {"mode": self.mode, "error": self.error, "failure": self.failure.to_dict()}
        plan, law = self.plan, self.law
        peak = np.abs(plan.dense.tau).max(axis=0) / limits.effort
        row = {
            "mode": self.mode, "error": self.error,
            "energy_J": plan.energy_J, "duration_s": plan.duration_s,
            "peak_effort_fraction": float(peak.max()),
            "zone_time_fraction": plan.zone_time_fraction,
            "solver_status": plan.solver_status, "iterations": plan.iterations, "wall_time_s": plan.wall_time_s,
            "law_method": None if law is None else law.method,
            "law_duration_s": None if law is None else law.duration,
            "law_energy_J": None if law is None else law.energy_J,
        }
        if self.failure is not None:
            row["failure"] = self.failure.to_dict()
        return row


@dataclass
class Comparison:
    """The study's inputs (the limits every plan and law kept) and one :class:`ModeResult` per mode."""

    robot: Robot
    zone: Zone
    start: np.ndarray
    goal: np.ndarray
    duration_s: float
    timing: Timing
    limits: Limits
    results: list[ModeResult]

    def rows(self) -> list[dict]:
        return [r.row(self.limits) for r in self.results]

    def to_dict(self) -> dict:
        """The JSON-ready form (``comparison.json``)."""
        return {"format": "zonetraj.comparison/1", "robot": self.robot.name, "model_hash": self.robot.model_hash,
                "zone": None if self.zone is None else {"alpha": self.zone.alpha, "combine": self.zone.combine,
                                                        "fraction": self.zone.fraction},
                "start": self.start.tolist(), "goal": self.goal.tolist(), "duration_s": self.duration_s,
                "objective": "energy", "timing": self.timing, "modes": self.rows()}

    def table(self) -> str:
        """The comparison as a text table."""
        head = (f"{'mode':<9}{'energy J':>10}{'T s':>7}{'peak τ/limit':>13}{'in zone':>9}"
                f"{self.timing + ' s':>12}{self.timing + ' J':>12}")
        lines = [head]
        for row in self.rows():
            if row.get("energy_J") is None:
                lines.append(f"{row['mode']:<9}  failed: {row['error']}")
                continue
            zone = "—" if row["zone_time_fraction"] is None else f"{100 * row['zone_time_fraction']:.0f}%"
            law_t = "—" if row["law_duration_s"] is None else f"{row['law_duration_s']:.3f}"
            law_e = "—" if row["law_energy_J"] is None else f"{row['law_energy_J']:.3f}"
            lines.append(f"{row['mode']:<9}{row['energy_J']:>10.3f}{row['duration_s']:>7.2f}"
                         f"{row['peak_effort_fraction']:>13.2f}{zone:>9}{law_t:>12}{law_e:>12}")
            if row["error"]:
                lines.append(f"{'':<9}  {self.timing} law failed: {row['error']}")
        return "\n".join(lines)

    @property
    def failures(self) -> list[ModeResult]:
        return [r for r in self.results if r.failure is not None]


def default_endpoints(robot: Robot, zone: Zone) -> tuple[np.ndarray, np.ndarray]:
    """Start and goal (n,) each: the configurations at 25% and 75% of every joint range, moved to
    the nearest point inside the zone (range-normalized distance) — the goal within the start's
    connected part of the zone, so that an inside motion exists."""
    low, high = robot.bounds.T
    start_target, goal_target = (low + f * (high - low) for f in DEFAULT_ENDPOINT_FRACTIONS)
    start = project_into_zone(robot, zone, start_target, ENDPOINT_MARGIN)
    part = zone.part(start)
    if part is not None and zone.part(project_into_zone(robot, zone, goal_target, ENDPOINT_MARGIN)) != part:
        goal_target = zone.nearest_in_part(part, goal_target)
    return start, project_into_zone(robot, zone, goal_target, ENDPOINT_MARGIN)


def _cheapest_free(found: Plan, inside: Plan, robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray,
                   duration_s: float, transcription: TranscriptionOptions, limits: Limits) -> Plan:
    """The cheapest free motion known, by the energy the study reports.

    ``free`` relaxes ``inside``, but IPOPT finds local optima: the free plan is solved again
    from the inside plan, and the inside plan itself is a feasible free motion. Reporting a
    free plan dearer than the inside one would misstate what the zone costs.
    """
    candidates = [found]
    try:
        candidates.append(plan(robot, start, goal, zone=zone, mode="free", objective="energy",
                               duration_s=duration_s, limits=limits, guess=inside, transcription=transcription))
    except SolverError:
        pass
    best = min(candidates, key=lambda p: p.energy_J)
    if inside.energy_J < best.energy_J:
        note = "the free solves ended in costlier local optima than the inside plan, a feasible free motion: kept it"
        return dataclasses.replace(inside, mode="free", notes=[*inside.notes, note])
    return best


def compare_modes(robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, *, duration_s: float | None = None,
                  timing: Timing = "toppra", transcription: TranscriptionOptions = TranscriptionOptions(),
                  limits: Limits | None = None, progress: Progress | None = None,
                  ruckig_tolerance: float | None = None) -> Comparison:
    """Plan start → goal (each (n,), rad or m) in every mode for minimum energy at one T (s;
    default DURATION_FACTOR × the naive line's shortest feasible T) and retime each path by
    ``timing`` (``ruckig_tolerance``: a Ruckig law's largest deviation from the path, rad or m;
    default the jerk-limited module's). ``progress`` is told each step; nothing is written
    (:func:`zonetraj.study.outputs.write_comparison` writes the results with their figures).
    """
    say = progress or (lambda message: None)
    law_options = {} if ruckig_tolerance is None else {"ruckig_tolerance": ruckig_tolerance}
    limits = limits or Limits.for_robot(robot)
    intervals = transcription.intervals or default_intervals(transcription.representation)
    if duration_s is None:
        duration_s = DURATION_FACTOR * shortest_naive_duration(robot, start, goal, limits)
        say(f"duration T = {duration_s:.3f} s ({DURATION_FACTOR:g}× the straight line's shortest)")
    results = []
    for mode in MODES:
        say(f"{mode}: planning (energy, T = {duration_s:.3f} s, {transcription.representation}, {intervals} intervals)")
        result = ModeResult(mode)
        try:
            result.plan = plan(robot, start, goal, zone=zone, mode=mode, objective="energy",
                               duration_s=duration_s, limits=limits, transcription=transcription)
            if mode == "free" and results and results[0].plan is not None:
                result.plan = _cheapest_free(result.plan, results[0].plan, robot, zone, start, goal, duration_s,
                                             transcription, limits)
            say(f"{mode}: {timing} law")
            result.law = plan_law(robot, result.plan, timing, limits=limits, zone=zone, **law_options)
        except ZonetrajError as exc:
            result.failure = Failure.of(exc)
            say(f"{mode}: failed: {exc}")
        results.append(result)
    return Comparison(robot=robot, zone=zone, start=np.asarray(start, float), goal=np.asarray(goal, float),
                      duration_s=float(duration_s), timing=timing, limits=limits, results=results)
