"""One start/goal pair in every zone mode: planned at one duration, timed, replayed in MuJoCo.

For one pair and one duration T, each mode of ``zonetraj.planning.MODES`` is planned for
minimum energy at T (so energies compare like for like), each plan is turned into a motion law
by every timing asked for — ``nlp``, the plan's own equal-duration motion, and a time-optimal
retiming such as ``toppra``, compared by duration — and each law is replayed in MuJoCo
(``mj_inverse`` at every sample: does MuJoCo agree on τ? and a tracking simulation: what the
actuators apply, and so the energy, the study reports). The free plan is the cheapest of its
solves from the straight line and from the inside plan and of the inside plan itself (free
relaxes inside, so it should never cost more). On arms of 6 joints or more
(``StudyOptions.from_free_joints``) inside and outside start from the free solve from the
straight line, which then runs once for all three modes. Whatever fails keeps its error as a
:class:`Failure` in the result instead of a number: a failed plan, law or replay never stops the
other modes.
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import SolverError, ZonetrajError
from zonetraj.laws.from_plans import plan_law
from zonetraj.laws.law import MotionLaw
from zonetraj.laws.options import Timing
from zonetraj.model.energy import ENERGY_MODELS, NEEDS_MOTORS, EnergyModel, MotorData, model_energy_J, motor_data_of
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning.options import MODES, ZONE_MODES, Mode, PlanOptions
from zonetraj.planning.planner import plan, shortest_naive_duration
from zonetraj.planning.result import Plan
from zonetraj.replay.inverse import inverse_replay
from zonetraj.replay.results import InverseReplay, TrackReplay
from zonetraj.replay.track import track_replay
from zonetraj.study._arguments import arm, configuration, pair_arguments, robot_limits
from zonetraj.study.observer import Observers, Stage, StudyObserver, StudyStage, mode_stages
from zonetraj.study.options import DURATION_FACTOR, StudyOptions
from zonetraj.zones.zone import Zone

FREE_IS_INSIDE = ("the free solves ended in costlier local optima than the inside plan, a feasible free motion: "
                  "kept it")
FREE_FROM_INSIDE = "the free solve warm-started from the inside plan was the cheapest: kept it"
FROM_FREE = "started from the pair's free plan (its solve from the straight line)"
FROM_FREE_FAILED = "started from the straight line: the pair's free solve from it failed"



@dataclass(frozen=True)
class Failure:
    """Why a step failed: the ``stage`` it failed in, the error's ``message`` and, for a
    solver, its report (fields of :class:`~zonetraj.errors.SolverError`; None where they do not
    apply)."""

    stage: Stage
    message: str
    solver: str | None = None
    status: str | None = None
    iterations: int | None = None
    violated: str | None = None

    @classmethod
    def of(cls, error: ZonetrajError, stage: Stage) -> Failure:
        if isinstance(error, SolverError):
            return cls(stage, str(error), error.solver, error.status, error.iterations, error.violated)
        return cls(stage, str(error))

    @property
    def code(self) -> str:
        """The solver's status, else "<solver> failed", else "failed" (an input error)."""
        return self.status or (f"{self.solver} failed" if self.solver else "failed")

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass
class LawResult:
    """One timing of one mode: the law and its two replays, or the failure that stopped them (a
    failed replay keeps the law)."""

    timing: Timing
    law: MotionLaw | None = None
    inverse: InverseReplay | None = None
    track: TrackReplay | None = None
    failure: Failure | None = None


@dataclass
class ModeResult:
    """One mode: its plan and a :class:`LawResult` per timing, or the failure that stopped the
    plan (then ``laws`` is empty)."""

    mode: Mode
    plan: Plan | None = None
    failure: Failure | None = None
    laws: list[LawResult] = field(default_factory=list)

    def law(self, timing: Timing) -> LawResult | None:
        """This mode's result for ``timing``, None when the plan failed."""
        return next((r for r in self.laws if r.timing == timing), None)

    @property
    def failures(self) -> list[Failure]:
        """The plan's failure, or those of its laws and replays."""
        return [self.failure] if self.failure else [r.failure for r in self.laws if r.failure]


@dataclass
class Comparison:
    """One pair's inputs (the limits every plan and law kept; ``duration_s`` NaN when no
    duration could be found) and one :class:`ModeResult` per mode, in ``MODES`` order."""

    robot: Robot
    zone: Zone
    start: np.ndarray
    goal: np.ndarray
    duration_s: float
    timings: tuple[Timing, ...]
    limits: Limits
    results: list[ModeResult]

    def result(self, mode: Mode) -> ModeResult:
        return next(r for r in self.results if r.mode == mode)

    def rows(self) -> list[dict[str, Any]]:
        """One dict per mode × timing (the columns of ``metrics.csv`` but ``pair`` and ``law``;
        :func:`metrics_row`), None where a number is missing."""
        motors = motor_data_of(self.robot)
        return [metrics_row(result, timing, motors) for result in self.results for timing in self.timings]

    @property
    def failures(self) -> list[Failure]:
        return [f for r in self.results for f in r.failures]


def _largest(values: np.ndarray) -> float | None:
    """max of (n,) values ignoring NaN (a joint without a limit); None when all are NaN."""
    finite = values[~np.isnan(values)]
    return float(finite.max()) if finite.size else None


def energy_column(model: EnergyModel) -> str:
    """metrics.csv's column of the energy model ``model``: ``energy_<model>_J``."""
    return f"energy_{model}_J"


ENERGY_COLUMNS = tuple(energy_column(model) for model in ENERGY_MODELS)


def _model_energies(track: TrackReplay | None, motors: MotorData | None) -> dict[str, float | None]:
    """Every energy model's energy of the track replay (J; :mod:`zonetraj.model.energy`), None
    without a replay, or without ``motors`` for the models that need them."""
    return {energy_column(model): None if track is None or (motors is None and model in NEEDS_MOTORS)
            else model_energy_J(model, track.t, track.tau, track.qd, motors) for model in ENERGY_MODELS}


def metrics_row(result: ModeResult, timing: Timing, motors: MotorData | None = None) -> dict[str, Any]:
    """The figures of one mode × timing, from MuJoCo's track replay (energy, work, effort,
    tracking, saturation, time in the zone, and every energy model's energy, ``energy_<model>_J``,
    those of ``motors`` None without them) and inverse replay (``model_torque_error``: the
    largest |τ_MuJoCo − τ_law| over the effort limit), beside the law's own energy by zonetraj's
    model (``model_energy_J``) and the plan's solver report. ``solver_status`` is the plan's, or
    the failure's :attr:`Failure.code` when a step failed. None where a number is missing."""
    done = result.law(timing) or LawResult(timing)
    failure = result.failure or done.failure
    plan, law, track, inverse = result.plan, done.law, done.track, done.inverse
    metrics = None if track is None else track.metrics
    return {
        "mode": result.mode, "timing": timing,
        "duration_s": None if law is None else law.duration_s,
        "energy_J": None if metrics is None else metrics.energy_J,
        "positive_work_J": None if metrics is None else metrics.positive_work_J,
        "effort_integral": None if metrics is None else metrics.effort_integral,
        "peak_effort_fraction": None if metrics is None else _largest(metrics.peak_effort_fraction),
        "max_tracking_error": None if metrics is None else float(metrics.max_tracking_error.max()),
        "saturation_fraction": None if track is None else track.saturation_fraction,
        "at_goal": None if track is None else track.at_goal,
        "zone_time_fraction": None if metrics is None else metrics.zone_time_fraction,
        "model_torque_error": None if inverse is None else inverse.max_torque_error_fraction,
        "model_energy_J": None if law is None else law.energy_J,
        "solver_status": (None if plan is None else plan.solver_status) if failure is None else failure.code,
        "iterations": None if plan is None else plan.iterations,
        "notes": None if plan is None or not plan.notes else "; ".join(plan.notes),
        "failed_stage": None if failure is None else failure.stage,
        "error": None if failure is None else failure.message,
        **_model_energies(track, motors),
    }


def pair_duration(robot: Robot, start: np.ndarray, goal: np.ndarray, limits: Limits,
                  factor: float = DURATION_FACTOR) -> float:
    """The pair's common T, s: ``factor`` × the shortest T at which the straight line start →
    goal ((n,) each, rad or m) keeps ``limits``.

    Raises:
        InputError: an argument is not of its documented type and shape, an endpoint is not
            finite or outside the joint box, or ``factor`` is not a positive number.
        SolverError: no T up to the free-time bound keeps the limits.
    """
    arm(robot)
    start, goal = configuration(robot, start, "start"), configuration(robot, goal, "goal")
    robot_limits(robot, limits)
    return checks.real(factor, "factor", positive=True) * shortest_naive_duration(robot, start, goal, limits)


class _FreeSolves:
    """The free solves of one pair at one T (``options.duration_s``, None: :func:`pair_duration`
    at ``options.duration_factor``) with ``options``' limits, transcription and solver; the solve
    from the straight line runs once however often it is asked for (the free mode's first
    candidate, and where the zone modes start on large arms)."""

    def __init__(self, robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, options: StudyOptions) -> None:
        self.robot, self.zone, self.start, self.goal, self.options = robot, zone, start, goal, options
        self.limits = options.limits_of(robot)
        self.duration_s = (pair_duration(robot, start, goal, self.limits, options.duration_factor)
                           if options.duration_s is None else options.duration_s)
        self._line: Plan | SolverError | None = None

    def solve(self, guess: Plan | None) -> Plan:
        options = self.options
        return plan(self.robot, self.start, self.goal, zone=self.zone, mode="free", objective="energy",
                    duration_s=self.duration_s, options=PlanOptions(limits=self.limits, guess=guess,
                                                                    transcription=options.transcription,
                                                                    solver=options.solver))

    def from_line(self) -> Plan:
        """The solve from the straight line (raises its SolverError, every time it is asked for)."""
        if self._line is None:
            try:
                self._line = self.solve(None)
            except SolverError as exc:
                self._line = exc
        if isinstance(self._line, SolverError):
            raise self._line
        return self._line


def free_plan(robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, *, inside: Plan | None,
              options: StudyOptions = StudyOptions()) -> Plan:
    """The cheapest free motion known start → goal ((n,) each, rad or m) at ``options.duration_s``
    (None: :func:`pair_duration` at ``options.duration_factor``), by the energy the study
    reports (J); ``options``' limits, transcription and solver for every solve.

    ``free`` relaxes ``inside``, but IPOPT finds local optima: with an inside plan, the free plan
    is solved again from it, and the inside plan itself is a feasible free motion. Reporting a
    free plan dearer than the inside one would misstate what the zone costs. The plan's notes
    say which candidate was kept when it is not the solve from the straight line (and why that
    solve is missing, if it failed).

    Raises:
        InputError: an argument is not of its documented type and shape (the endpoints finite
            and within the joint box).
        SolverError: the solve from the straight line failed and there is no inside plan.
    """
    start, goal = pair_arguments(robot, zone, start, goal, options)
    if inside is not None:
        checks.instance(inside, Plan, "inside", "the pair's inside plan (zonetraj.plan(…, mode=\"inside\")), or None")
    return _cheapest_free(_FreeSolves(robot, zone, start, goal, options), inside)


def _cheapest_free(solves: _FreeSolves, inside: Plan | None) -> Plan:
    """:func:`free_plan` of the pair of ``solves``."""
    if inside is None:
        return solves.from_line()
    try:
        best: Plan | None = solves.from_line()
        lost: list[str] = []
    except SolverError as exc:
        best, lost = None, [f"the free solve from the straight line failed ({exc.status}): {exc}"]
    with contextlib.suppress(SolverError):
        warm = solves.solve(inside)
        if best is None or warm.energy_J < best.energy_J:
            best = dataclasses.replace(warm, notes=[*warm.notes, *lost, FREE_FROM_INSIDE])
    if best is None or inside.energy_J <= best.energy_J:  # a tie is the inside motion itself
        return dataclasses.replace(inside, mode="free", notes=[*inside.notes, *lost, FREE_IS_INSIDE])
    return best


def _zone_mode_guess(solves: _FreeSolves) -> tuple[Plan | None, list[str]]:
    """Where a zone mode of a large arm starts (:meth:`StudyOptions.from_free`): the pair's free
    solve from the straight line, or the straight line (None) when that solve failed; and the
    note saying which."""
    try:
        return solves.from_line(), [FROM_FREE]
    except SolverError as exc:
        return None, [f"{FROM_FREE_FAILED} ({exc.status})"]


@contextlib.contextmanager
def _step(told: Observers, mode: Mode | None, stage: StudyStage, *failing: ModeResult | LawResult) -> Iterator[None]:
    """The block as ``stage`` to the observers; a ZonetrajError in it becomes the ``failure`` of
    each of ``failing``."""
    with told.stage(mode, stage):
        try:
            yield
        except ZonetrajError as exc:
            for result in failing:
                result.failure = Failure.of(exc, stage.kind)


def _at_duration(robot: Robot, start: np.ndarray, goal: np.ndarray, options: StudyOptions, told: Observers,
                 mode: Mode | None, *failing: ModeResult) -> StudyOptions:
    """``options`` with the robot's limits where they give none and, without a T, the pair's own
    (:func:`pair_duration`: the stage ``duration`` of ``mode``, whose failure is each of
    ``failing``'s and leaves the T None)."""
    limits = options.limits_of(robot)
    options = dataclasses.replace(options, limits=limits)
    if options.duration_s is None:
        with _step(told, mode, StudyStage("duration"), *failing):
            options = dataclasses.replace(options, duration_s=pair_duration(robot, start, goal, limits,
                                                                            options.duration_factor))
    return options


def run_mode(robot: Robot, zone: Zone, mode: Mode, start: np.ndarray, goal: np.ndarray, *,
             options: StudyOptions = StudyOptions(), inside: Plan | None = None,
             observers: Sequence[StudyObserver] | None = None) -> ModeResult:
    """One mode of one pair: start → goal ((n,) each, rad or m) planned for minimum energy at
    ``options.duration_s`` (s; None: :func:`pair_duration` at ``options.duration_factor``, a
    stage of its own), timed by every one of ``options.timings`` and, with ``options.replay``,
    each law replayed in MuJoCo. ``inside`` is the pair's inside plan, which the ``free`` mode
    starts from and keeps when cheaper (:func:`free_plan`); other modes ignore it. On arms of
    ``options.from_free_joints`` joints or more, ``inside`` and ``outside`` start from the
    pair's free solve from the straight line, solved first (in their planning stage). A failed
    step is the result's or its law's ``failure``, never raised. The ``observers`` are told each
    stage (pair None) and the stages a failure skips, not the study's start and end.

    Raises:
        InputError: an argument is not of its documented type and shape (the endpoints finite
            and within the joint box), before any work.
    """
    start, goal = pair_arguments(robot, zone, start, goal, options)
    checks.choice(mode, MODES, "mode")
    if inside is not None:
        checks.instance(inside, Plan, "inside", "the pair's inside plan (zonetraj.plan(…, mode=\"inside\")), or None")
    return _run_mode(robot, zone, mode, start, goal, options, inside, Observers(observers), None)


def _run_mode(robot: Robot, zone: Zone, mode: Mode, start: np.ndarray, goal: np.ndarray, options: StudyOptions,
              inside: Plan | None, told: Observers, solves: _FreeSolves | None) -> ModeResult:
    """:func:`run_mode`, its stages told as those of the pair ``told.pair``; ``solves``: the
    pair's free solves shared between its modes (None: this mode's own)."""
    result = ModeResult(mode)
    options = _at_duration(robot, start, goal, options, told, mode, result)
    if result.failure is not None:  # no T: nothing to plan
        told.skipped(mode, mode_stages(options.timings, options.replay))
        return result
    with _step(told, mode, StudyStage("planning"), result):
        solves = solves or _FreeSolves(robot, zone, start, goal, options)
        if mode == "free":
            result.plan = _cheapest_free(solves, inside)
        else:
            guess, notes = (_zone_mode_guess(solves) if mode in ZONE_MODES and options.from_free(robot)
                            else (None, []))
            planned = plan(robot, start, goal, zone=zone, mode=mode, objective="energy",
                           duration_s=options.duration_s,
                           options=PlanOptions(limits=options.limits, guess=guess, transcription=options.transcription,
                                               solver=options.solver))
            result.plan = dataclasses.replace(planned, notes=[*planned.notes, *notes]) if notes else planned
    if result.plan is None:
        told.skipped(mode, mode_stages(options.timings, options.replay) - 1)
    for timing in options.timings if result.plan is not None else ():
        law = LawResult(timing)
        result.laws.append(law)
        with _step(told, mode, StudyStage("timing", timing), law):
            law.law = plan_law(robot, result.plan, timing, limits=options.limits, zone=zone,
                               ruckig_tolerance=options.ruckig_tolerance)
        if options.replay and law.law is not None:
            with _step(told, mode, StudyStage("replay", timing), law):
                law.inverse = inverse_replay(robot, law.law)
                law.track = track_replay(robot, law.law, zone=zone)  # the zone: the track's time in it
        elif options.replay:
            told.skipped(mode, 1)
    return result


def compare_modes(robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, *,
                  options: StudyOptions = StudyOptions(), observers: Sequence[StudyObserver] | None = None
                  ) -> Comparison:
    """Plan start → goal (each (n,), rad or m) in every mode for minimum energy at one T (s:
    ``options.duration_s``, default ``duration_factor`` × the straight line's shortest feasible
    T), time each plan by every one of ``options.timings`` and, with ``options.replay``, replay
    each law in MuJoCo (inverse and computed-torque tracking at the model's timestep):
    :func:`run_mode` per mode, the free mode given the inside plan (:class:`StudyOptions` for
    the rest). The ``observers`` (:mod:`zonetraj.study.observer`; default: one that logs to
    ``zonetraj.study``) are told the start, each stage with its wall time, and the end. Nothing
    is written (:mod:`zonetraj.study.outputs` writes).

    Raises:
        InputError: an argument is not of its documented type and shape (the endpoints finite
            and within the joint box), before any work.
    """
    start, goal = pair_arguments(robot, zone, start, goal, options)
    told = Observers(observers)
    with told.study(comparison_stages(options)):
        return compare_pair(robot, zone, start, goal, options=options, observers=told.observers)


def comparison_stages(options: StudyOptions) -> int:
    """How many stages one pair's comparison runs: every mode's, and its duration's when
    ``options`` give no T."""
    return int(options.duration_s is None) + len(MODES) * mode_stages(options.timings, options.replay)


def compare_pair(robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, *,
                 options: StudyOptions = StudyOptions(), observers: Sequence[StudyObserver] | None = None,
                 pair: str | None = None) -> Comparison:
    """:func:`compare_modes` as one pair (named ``pair``, or None) of a larger study: the
    ``observers`` are told its stages, not the study's start and end."""
    told = Observers(observers, pair)
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    results = [ModeResult(mode) for mode in MODES]
    options = _at_duration(robot, start, goal, options, told, None, *results)
    solves = None if options.duration_s is None else _FreeSolves(robot, zone, start, goal, options)
    for k, mode in enumerate(MODES):
        if results[k].failure is None:
            inside = next((r.plan for r in results if r.mode == "inside"), None)
            results[k] = _run_mode(robot, zone, mode, start, goal, options, inside, told, solves)
        else:
            told.skipped(mode, mode_stages(options.timings, options.replay))
    return Comparison(robot=robot, zone=zone, start=start, goal=goal,
                      duration_s=float("nan") if options.duration_s is None else options.duration_s,
                      timings=options.timings, limits=options.limits_of(robot), results=results)
