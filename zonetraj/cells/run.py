"""A cell's cycle planned under its takt: the arm mounted, the points resolved, each move's
energy–time front, the takt split three ways (energy-optimal, one speed override,
time-optimal then wait), the energy-optimal split re-planned at its durations, each strategy's
cycle as one law, and the energy-optimal cycle tracked in MuJoCo.

Energies are under the cell's energy model. Each strategy's cycle energy is that of its whole
cycle law (moves, dwells and the wait), measured on the law's samples; the split's prediction
from the fronts' fits is reported beside it. With ``compare_modes`` the fronts and the
energy-optimal split are run in the other mode too (``inside`` ↔ ``free``), so the report can
say whether the zone changes the answer.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from zonetraj.cells.cycle import CycleLaw, cycle_parts, join_laws
from zonetraj.cells.front import Front, FrontOptions, front_above, time_optimal_plan, warm_options
from zonetraj.cells.points import CellPoint, resolve_points
from zonetraj.cells.spec import CellMode, CellSpec
from zonetraj.cells.takt import (
    TaktSplit,
    check_takt,
    slowed_law,
    speed_override_split,
    split_takt,
    time_optimal_wait_split,
)
from zonetraj.errors import InputError
from zonetraj.laws.from_plans import nlp_law
from zonetraj.laws.law import MotionLaw
from zonetraj.model.energy import require_motor_data
from zonetraj.model.limits import Limits
from zonetraj.model.mounting import mounted_robot
from zonetraj.model.robot import Robot
from zonetraj.planning import ObjectiveOptions, Plan, PlanOptions, ZoneModeOptions, plan
from zonetraj.planning.zone_modes import inside_endpoints
from zonetraj.replay.results import TrackReplay
from zonetraj.replay.track import track_replay
from zonetraj.zones.analysis import ZoneOptions, analyze
from zonetraj.zones.zone import Zone

DEFAULT_POINTS = 8
DEFAULT_SPAN = 3.0
LAW_PERIOD_S = 1e-3
MODEL_FILE = "model.xml"  # the mounted arm, when the cell changes the model
SAME_DURATION = 1e-9  # a split's T this close (relative) to a front plan's is that plan's


@dataclass(frozen=True)
class StrategyResult:
    """One way of filling the takt: its ``split`` (durations, predicted energy), the moves'
    ``laws`` (name → law at the split's durations) and the ``cycle`` they make."""

    split: TaktSplit
    laws: dict[str, MotionLaw]
    cycle: CycleLaw


@dataclass(frozen=True)
class ModeComparison:
    """The energy-optimal split in the other ``mode``: its fronts and split (from the fits, not
    re-planned), or why it could not run (``skipped``)."""

    mode: CellMode
    fronts: dict[str, Front] | None = None
    split: TaktSplit | None = None
    skipped: str | None = None


@dataclass(frozen=True)
class CellRun:
    """Everything a cell's run found (module docstring); ``cpu_time_s``: stage → CPU s."""

    spec: CellSpec
    robot: Robot
    zone: Zone
    points: dict[str, CellPoint]
    point_notes: dict[str, str]
    fronts: dict[str, Front]
    strategies: dict[str, StrategyResult]
    replans: dict[str, Plan]
    replay: TrackReplay
    comparison: ModeComparison | None
    front_points: int
    span: float
    cpu_time_s: dict[str, float]

    @property
    def moves(self) -> list[tuple[str, str, str]]:
        """(move name, start point, goal point) of each move, in cycle order."""
        return list(zip(self.spec.move_names, self.spec.moves[:-1], self.spec.moves[1:]))

    @property
    def closure_error(self) -> np.ndarray:
        """(n,) |q at the replay's end − q at the cycle's start|, rad or m: how far from closed."""
        return np.abs(self.replay.q[-1] - self.strategies["energy_optimal"].cycle.law.q[0])


def step_count(spec: CellSpec, points: int, compare_modes: bool) -> int:
    """The progress steps of :func:`run_cell`: per move its time-optimal plan, its front's points
    and its re-plan (and the other mode's front with ``compare_modes``), and the replay."""
    moves = len(spec.moves) - 1
    return moves * (points + 2) + (moves * (points + 1) if compare_modes else 0) + 1


def _plan_options(spec: CellSpec, robot: Robot) -> PlanOptions:
    motors = require_motor_data(robot, spec.energy)
    return PlanOptions(limits=Limits.for_robot(robot),
                       objective_options=ObjectiveOptions(energy_model=spec.energy, motors=motors))


def _placed_in_zone(robot: Robot, zone: Zone, points: dict[str, CellPoint], where: Path
                    ) -> tuple[dict[str, CellPoint], dict[str, str]]:
    """The points for ``inside`` moves: kept where inside the zone, moved onto its margin where
    on its boundary (as the planner would move a move's endpoints, done once so every move
    through the point meets there). Raises InputError naming a point outside the zone."""
    placed, notes = {}, {}
    for name, point in points.items():
        moved: list[str] = []
        try:
            q, _ = inside_endpoints(robot, zone, point.q, point.q, ZoneModeOptions(), moved)
        except InputError as exc:
            raise InputError(f"{where}: [points.{name}] is {exc}; or set mode = \"free\"") from None
        placed[name] = dataclasses.replace(point, q=q) if moved else point
        if moved:
            notes[name] = "; ".join(moved)
    return placed, notes


def _fronts(robot: Robot, zone: Zone, points: dict[str, CellPoint], moves: list[tuple[str, str, str]],
            spec: CellSpec, mode: CellMode, front: FrontOptions, options: PlanOptions,
            step: Callable[[str], None]) -> dict[str, Front]:
    """Each move's front in ``mode``: every move's time-optimal plan first, so a takt below the
    cycle's minimum is refused (InputError) before any front point is planned."""
    fastest = {}
    for name, a, b in moves:
        step(f"{name} {mode}: time-optimal plan")
        fastest[name] = time_optimal_plan(robot, points[a].q, points[b].q, zone, mode, options)
    check_takt([plan_.duration_s for plan_ in fastest.values()], float(sum(spec.dwell_s)), spec.takt_s)
    fronts = {}
    for name, _, _ in moves:

        def told(i: int, total: int, name: str = name) -> None:
            step(f"{name} {mode}: front point {i}/{total}")

        fronts[name] = front_above(robot, fastest[name], zone, mode, front=front, options=options, on_point=told)
    return fronts


def run_cell(spec: CellSpec, out: str | Path, *, front_points: int = DEFAULT_POINTS, span: float = DEFAULT_SPAN,
             compare_modes: bool = False, step: Callable[[str], None] | None = None, recheck: int = 1) -> CellRun:
    """Run the cell ``spec`` (module docstring); the mounted model is written to
    ``out``/model.xml when the mounting changes it. ``step(label)`` is called before each of
    the :func:`step_count` steps. ``recheck``: the cold re-checks per front
    (:func:`zonetraj.cells.front.energy_time_front`; ``zonetraj layout`` saves them).

    Raises:
        InputError, ModelError: the arm, a point or the takt do not fit (one line naming it).
        SolverError: a plan or the replay failed.
    """
    step = step or (lambda label: None)
    clock: dict[str, float] = {}

    def timed(stage: str, started: float) -> None:
        clock[stage] = clock.get(stage, 0.0) + time.process_time() - started

    started = time.process_time()
    robot = mounted_robot(spec.model, spec.mounting, Path(out) / MODEL_FILE)
    zone = analyze(robot, ZoneOptions()).zone
    points = resolve_points(spec, robot, zone)
    notes: dict[str, str] = {}
    if spec.mode == "inside":
        points, notes = _placed_in_zone(robot, zone, points, spec.path)
    options = _plan_options(spec, robot)
    limits = options.limits
    assert limits is not None  # _plan_options sets them
    moves = list(zip(spec.move_names, spec.moves[:-1], spec.moves[1:]))
    dwell = float(sum(spec.dwell_s))
    timed("setup", started)

    started = time.process_time()
    front = FrontOptions(points=front_points, span=span, recheck=recheck)
    fronts = _fronts(robot, zone, points, moves, spec, spec.mode, front, options, step)
    timed("fronts", started)
    ordered = [fronts[name] for name, _, _ in moves]
    splits = {"energy_optimal": split_takt(ordered, dwell, spec.takt_s),
              "speed_override": speed_override_split(ordered, dwell, spec.takt_s),
              "time_optimal_wait": time_optimal_wait_split(ordered, dwell, spec.takt_s)}

    started = time.process_time()
    kept = zone if spec.mode == "inside" else None
    replans, optimal_laws = {}, {}
    for (name, a, b), T in zip(moves, splits["energy_optimal"].durations_s):
        step(f"{name}: re-planned at T = {T:.3f} s")
        replans[name] = replan_at(robot, zone, spec.mode, points[a].q, points[b].q, fronts[name], float(T), options)
        optimal_laws[name] = nlp_law(robot, replans[name], limits, zone=kept, dt=LAW_PERIOD_S)
    fastest = {name: nlp_law(robot, fronts[name].time_optimal, limits, zone=kept, dt=LAW_PERIOD_S)
               for name, _, _ in moves}
    factor = float(splits["speed_override"].durations_s[0] / ordered[0].minimum_duration_s)
    slowed = {name: slowed_law(law, factor, robot, dt=LAW_PERIOD_S) if factor > 1 else law
              for name, law in fastest.items()}
    timed("replans", started)

    def cycle(laws: dict[str, MotionLaw], wait_s: float) -> CycleLaw:
        return join_laws(robot, cycle_parts(list(laws.items()), spec.dwell_s, robot, limits, wait_s), limits,
                         spec.energy, options.objective_options.motors)

    strategies = {
        "energy_optimal": StrategyResult(splits["energy_optimal"], optimal_laws,
                                         cycle(optimal_laws, splits["energy_optimal"].idle_s)),
        "speed_override": StrategyResult(splits["speed_override"], slowed, cycle(slowed, 0.0)),
        "time_optimal_wait": StrategyResult(splits["time_optimal_wait"], fastest,
                                            cycle(fastest, splits["time_optimal_wait"].idle_s))}

    started = time.process_time()
    step("replay: tracking the energy-optimal cycle in MuJoCo")
    replay = track_replay(robot, strategies["energy_optimal"].cycle.law, zone=zone)
    timed("replay", started)

    comparison = None
    if compare_modes:
        started = time.process_time()
        comparison = _other_mode(spec, robot, zone, points, moves, dwell, front, options, step)
        timed("compare_modes", started)
    return CellRun(spec=spec, robot=robot, zone=zone, points=points, point_notes=notes, fronts=fronts,
                   strategies=strategies, replans=replans, replay=replay, comparison=comparison,
                   front_points=front_points, span=span, cpu_time_s=clock)


def replan_at(robot: Robot, zone: Zone, mode: CellMode, start: np.ndarray, goal: np.ndarray, front: Front,
            duration_s: float, options: PlanOptions) -> Plan:
    """The least-energy plan of the move at ``duration_s`` (s): the front's own plan where T is
    T_min (the time-optimal plan, the only motion there) or a front point's duration (to
    :data:`SAME_DURATION` relative: the split lands on the fits' vertices, measured plans), else
    planned warm from the nearest front point (the time-optimal plan below the first point)."""
    known = [(front.minimum_duration_s, front.time_optimal), *((p.duration_s, p.plan) for p in front.points)]
    duration, kept = min(known, key=lambda known: abs(known[0] - duration_s))
    if abs(duration - duration_s) <= SAME_DURATION * duration_s:
        return kept
    nearest = min(front.points, key=lambda p: abs(p.duration_s - duration_s))
    guess = front.time_optimal if front.points[0].duration_s > duration_s else nearest.plan
    return plan(robot, start, goal, zone, mode, "energy", duration_s=duration_s, options=warm_options(options, guess))


def _other_mode(spec: CellSpec, robot: Robot, zone: Zone, points: dict[str, CellPoint],
                moves: list[tuple[str, str, str]], dwell: float, front: FrontOptions,
                options: PlanOptions, step: Callable[[str], None]) -> ModeComparison:
    """The energy-optimal split in the mode the cell does not use (:class:`ModeComparison`)."""
    other: CellMode = "free" if spec.mode == "inside" else "inside"
    if other == "inside":
        try:
            points, _ = _placed_in_zone(robot, zone, points, spec.path)
        except InputError as exc:
            return ModeComparison(other, skipped=str(exc))
    fronts = _fronts(robot, zone, points, moves, spec, other, front, options, step)  # the cell's own front options
    return ModeComparison(other, fronts, split_takt([fronts[name] for name, _, _ in moves], dwell, spec.takt_s))
