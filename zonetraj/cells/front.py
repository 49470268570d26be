"""A move's energy–time front: the least energy E(T) of a rest-to-rest move as a function of its
duration T, from its time-optimal duration T_min up to ``span``·T_min, and the cycle's front
from its moves' fronts.

T_min is the planner's own minimum time (``plan(..., objective="time")``) in the move's mode:
the same NLP, limits, zone constraint and transcription as the energy plans, so every energy
plan above T_min is feasible for the same problem (TOPPRA on the straight line would time a
path the energy plans do not keep, and in ``inside`` mode a path that may leave the zone).
Each point is an energy optimum at its T by warm-started continuation: the first from the
time-optimal plan stretched to its T (slowing a motion keeps its velocity and acceleration
limits), each next from its neighbour's plan. Since E*(T) does not rise (below), a point whose
energy rises above its neighbour's is a worse local optimum: it is solved once more from the
neighbour's plan held at the goal for the extra time (a motion of the new T with the
neighbour's energy), the lower kept. At ``recheck`` points a cold solve (from the straight
line) is run as well; the lowest is kept and every energy is reported.

The fit is the lower convex hull of the points and of (T_min, energy of the time-optimal plan),
cut at its lowest point (flat after it): piecewise linear, exact at its vertices (measured
plans), convex and non-increasing by construction with no model of E(T) assumed, so the
equal-marginal-cost split (:mod:`zonetraj.cells.takt`) has one answer and lands on measured
durations except for one move. Non-increasing is exact for the energy models where holding
still costs nothing (``mechanical``, ``positive``, ``bus``): a move of duration T done in
T' < T and then held at the goal costs E(T'), so E*(T) ≤ E*(T'). Under ``copper`` and
``electrical`` holding costs P_hold (``Front.hold_power_W``) and the same argument gives only
E*(T) ≤ E*(T') + P_hold·(T − T'). At T_min the feasible motions shrink to the time-optimal
one, so its energy is the front's value there.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError, SolverError
from zonetraj.model.energy import EnergyModel, model_energy_J, model_power_W
from zonetraj.model.robot import Robot
from zonetraj.planning import BSplineMotion, Mode, Plan, PlanOptions, plan
from zonetraj.zones.zone import Zone

# The first point's T is (1 + FIRST_POINT_LEAD)·T_min: at T_min itself the energy NLP's feasible
# set is (nearly) the time-optimal motion alone, where IPOPT converges badly.
FIRST_POINT_LEAD = 0.05
# IPOPT's barrier for a solve warm-started from a neighbour's optimum: a small fixed first μ keeps
# the first iterates near the guess (the planner's adaptive μ starts from the iterate's own
# complementarity and pushes it into the interior). On bench_cells' rpr3 cycle the points' CPU
# time fell from 0.86 to 0.56 of cold solves', at as low energies (docs/cells.md, "Speed").
WARM_IPOPT = {"mu_strategy": "monotone", "mu_init": 1e-3}


@dataclass(frozen=True)
class FrontOptions:
    """How a front is sampled.

    Attributes:
        points: energy optima on the front, ≥ 2.
        span: the longest T over T_min, > 1 + FIRST_POINT_LEAD.
        recheck: how many points are also solved cold (:func:`recheck_indices`), 0 … points.
    """

    points: int = 8
    span: float = 3.0
    recheck: int = 1

    def __post_init__(self) -> None:
        checks.integer(self.points, "points", minimum=2)
        if checks.real(self.span, "span", positive=True) <= 1 + FIRST_POINT_LEAD:
            raise InputError(f"span {self.span:g} must exceed {1 + FIRST_POINT_LEAD:g}: the front runs from "
                             f"{1 + FIRST_POINT_LEAD:g}·T_min to span·T_min")
        if checks.integer(self.recheck, "recheck", minimum=0) > self.points:
            raise InputError(f"recheck {self.recheck} must be at most points = {self.points}")


@dataclass(frozen=True)
class FrontPoint:
    """One point of a front: an energy-optimal plan at a fixed duration.

    Attributes:
        duration_s: T, s.
        energy_J: the kept plan's energy under the front's energy model, J (dense samples,
            trapezoid rule: :func:`zonetraj.model.energy.model_energy_J`).
        plan: the kept plan: the lowest-energy solve of the point (warm, held or cold).
        iterations: IPOPT iterations of the warm solve (of the cold retry if the warm one failed).
        warm: the kept plan was warm-started from its neighbour (the first point: from the
            time-optimal plan), stretched or ``held``.
        cold_energy_J: a cold solve's energy at the re-check points (J), else None (also where
            the re-check's solve failed: ``cold_status`` says why).
        warm_energy_J: the warm solve's energy (J); None where it failed and a cold retry ran.
        cpu_time_s: CPU time of this point's warm solve and any cold retry, s (``time.process_time``).
        cold_cpu_time_s: CPU time of the re-check's cold solve, s; None where none ran or where it
            was the retry of a failed warm solve (its time is then in ``cpu_time_s``).
        cold_status: IPOPT's status of the re-check's cold solve (a failed one's too), else None.
        held_energy_J: the energy of the solve from the neighbour held at the goal (J), where the
            first solve's rose above the neighbour's; else None (also where that solve failed).
        held: the kept plan is that solve's.
    """

    duration_s: float
    energy_J: float
    plan: Plan
    iterations: int
    warm: bool
    cold_energy_J: float | None = None
    warm_energy_J: float | None = None
    cpu_time_s: float = 0.0
    cold_cpu_time_s: float | None = None
    cold_status: str | None = None
    held_energy_J: float | None = None
    held: bool = False


@dataclass(frozen=True)
class Front:
    """A move's energy–time front (module docstring).

    Attributes:
        mode: the planning mode of every plan of the front.
        start, goal: (n,) the move's endpoints, rad or m (the plans', after any projection).
        minimum_duration_s: T_min, the move's time-optimal duration, s.
        points: the energy optima, T ascending, all above T_min.
        knee_index: the index in ``points`` of the knee (:func:`knee_index`): the point farthest
            below the chord from the first point to the last, T and E each scaled to [0, 1].
        time_optimal: the time-optimal plan (its duration is T_min).
        time_optimal_energy_J: its energy under ``energy_model``, J: the front's value at T_min.
        hold_power_W: the power of holding still at ``goal`` under ``energy_model`` (τ = G(q)
            and the springs; q̇ = 0), W: 0 for the mechanical models, the copper loss of the
            holding currents for ``copper`` and ``electrical``.
        energy_model: the model of every energy above (the options' ``energy_model``).
    """

    mode: Mode
    start: np.ndarray
    goal: np.ndarray
    minimum_duration_s: float
    points: tuple[FrontPoint, ...]
    knee_index: int
    time_optimal: Plan
    time_optimal_energy_J: float
    hold_power_W: float
    energy_model: EnergyModel = "mechanical"

    @cached_property
    def hull(self) -> tuple[np.ndarray, np.ndarray]:
        """The fit's vertices (T (V,) s ascending from T_min, E (V,) J non-increasing): the lower
        convex hull of (T_min, time-optimal energy) and the points, up to its lowest vertex."""
        durations = np.array([self.minimum_duration_s, *(p.duration_s for p in self.points)])
        energies = np.array([self.time_optimal_energy_J, *(p.energy_J for p in self.points)])
        keep = lower_hull(durations, energies)
        lowest = int(np.argmin(energies[keep]))
        keep = keep[:lowest + 1]
        return durations[keep], energies[keep]

    @property
    def slopes(self) -> np.ndarray:
        """(V−1,) dE/dT of the fit's segments, J/s: negative, ascending (convexity)."""
        durations, energies = self.hull
        return np.diff(energies) / np.diff(durations)

    def _check_duration(self, duration_s: float) -> float:
        T = checks.real(duration_s, "duration_s", positive=True)
        if self.minimum_duration_s * (1 - 1e-12) > T:
            raise InputError(f"duration {T:g} s is below the move's time-optimal duration "
                             f"{self.minimum_duration_s:g} s: give at least that")
        return T

    def energy_at(self, duration_s: float) -> float:
        """E(T) on the fit, J, at T ≥ T_min (s): linear between the hull's vertices, the last
        vertex's energy beyond it (an upper bound there when holding is free: module docstring).

        Raises:
            InputError: T below T_min or not a positive number.
        """
        durations, energies = self.hull
        return float(np.interp(self._check_duration(duration_s), durations, energies))

    def marginal_J_per_s(self, duration_s: float) -> float:
        """dE/dT on the fit at T (s), J/s, ≤ 0: the slope of the hull segment holding T (at a
        vertex the segment to its right: the derivative from the right), 0 beyond the last vertex.

        Raises:
            InputError: T below T_min or not a positive number.
        """
        durations, _ = self.hull
        T = self._check_duration(duration_s)
        segment = int(np.searchsorted(durations, T, side="right")) - 1
        return float(self.slopes[segment]) if segment < len(durations) - 1 else 0.0

    def rows(self, move_name: str) -> list[dict]:
        """pareto.csv's rows of this front: move, mode, duration_s (s), energy_J (J), one per
        point in T order."""
        return [{"move": move_name, "mode": self.mode, "duration_s": p.duration_s, "energy_J": p.energy_J}
                for p in self.points]


def lower_hull(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the lower convex hull's vertices of the points (x, y) (K,), x ascending
    (Andrew's monotone chain; points on a hull edge are not vertices)."""
    order = np.argsort(x, kind="stable")
    kept: list[int] = []
    for i in order:
        while len(kept) >= 2:
            a, b = kept[-2], kept[-1]
            cross = (x[b] - x[a]) * (y[i] - y[a]) - (y[b] - y[a]) * (x[i] - x[a])
            if cross > 0:  # a → b → i turns left: b is a vertex
                break
            kept.pop()
        kept.append(int(i))
    return np.array(kept, dtype=int)


def knee_index(durations: np.ndarray, energies: np.ndarray) -> int:
    """The index of the knee of the points (T (K,), E (K,)): the point farthest below the chord
    from the first to the last, each axis scaled to [0, 1] by its range (0 for fewer than 3 points
    or a flat front)."""
    if len(durations) < 3 or np.ptp(energies) == 0:
        return 0
    x = (durations - durations[0]) / np.ptp(durations)
    y = (energies - energies.min()) / np.ptp(energies)
    chord = y[0] + (y[-1] - y[0]) * (x - x[0]) / (x[-1] - x[0])
    return int(np.argmax(chord - y))


def plan_energy_J(plan_: Plan, options: PlanOptions) -> float:
    """The plan's energy under the options' energy model, J, on its dense samples."""
    objective = options.objective_options
    dense = plan_.dense
    return model_energy_J(objective.energy_model, dense.t, dense.tau, dense.qd, objective.motors)


def hold_power_W(robot: Robot, q: np.ndarray, options: PlanOptions) -> float:
    """The power of holding ``robot`` still at q (n,) under the options' energy model, W
    (τ = inverse dynamics at rest: gravity and springs)."""
    objective = options.objective_options
    rest = np.zeros((1, robot.n))
    tau = robot.dynamics.inverse(np.asarray(q, dtype=float)[None, :], rest, rest)
    return float(model_power_W(objective.energy_model, tau, rest, objective.motors)[0])


def durations_of(minimum_duration_s: float, points: int, span: float) -> np.ndarray:
    """The front's durations (points,), s: geometric from (1 + FIRST_POINT_LEAD)·T_min to
    span·T_min, denser where E(T) falls fastest."""
    return np.geomspace((1 + FIRST_POINT_LEAD) * minimum_duration_s, span * minimum_duration_s, points)


def recheck_indices(points: int, recheck: int) -> set[int]:
    """The indices of the points re-checked by a cold solve (``recheck`` ≤ ``points`` of them,
    distinct): every (points/recheck)-th from the last down (the farthest from where the
    continuation started), so the first comes last (it starts from the time-optimal plan, not
    from a neighbour): with 8 points, 1 re-check is point 7, 2 are points 3 and 7."""
    return {points - 1 - (k * points) // recheck for k in range(recheck)}


def energy_time_front(robot: Robot, start: np.ndarray, goal: np.ndarray, zone: Zone | None, mode: Mode, *,
                      front: FrontOptions = FrontOptions(), options: PlanOptions = PlanOptions(),
                      on_point: Callable[[int, int], None] | None = None) -> Front:
    """The energy–time front of the move start → goal ((n,) each, rad or m) in ``mode``.

    T_min is the planner's minimum time in ``mode`` (module docstring); then ``front.points``
    energy optima at T from (1 + FIRST_POINT_LEAD)·T_min to front.span·T_min
    (:func:`durations_of`), each warm-started from the one before; at ``front.recheck`` of them
    (:func:`recheck_indices`) a cold solve too, the lower energy kept.

    Args:
        zone: the zone (modes ``inside`` and ``outside``).
        options: the plans' options (limits, energy model and motors, transcription, solver);
            their ``guess`` is replaced by the continuation's.
        on_point: called as on_point(i, total) after point i (1-based) of total = ``front.points``.

    Raises:
        InputError: bad arguments (as :func:`zonetraj.planning.plan`'s, ``front`` not FrontOptions).
        SolverError: the time-optimal plan failed, or a point failed warm and again cold (IPOPT's
            status; the message names the point and its T).
    """
    checks.instance(front, FrontOptions, "front", "pass FrontOptions(points=…, span=…, recheck=…)")
    return front_above(robot, time_optimal_plan(robot, start, goal, zone, mode, options), zone, mode, front=front,
                       options=options, on_point=on_point)


def time_optimal_plan(robot: Robot, start: np.ndarray, goal: np.ndarray, zone: Zone | None, mode: Mode,
                      options: PlanOptions = PlanOptions()) -> Plan:
    """The move's minimum-time plan in ``mode`` (its duration is the front's T_min), solved from the
    straight line whatever ``options.guess``. Errors as :func:`zonetraj.planning.plan`'s."""
    return plan(robot, start, goal, zone, mode, "time", options=dataclasses.replace(options, guess=None))


def front_above(robot: Robot, fastest: Plan, zone: Zone | None, mode: Mode, *, front: FrontOptions = FrontOptions(),
                options: PlanOptions = PlanOptions(), on_point: Callable[[int, int], None] | None = None) -> Front:
    """:func:`energy_time_front` of the move ``fastest`` (its :func:`time_optimal_plan`) goes
    between, from that plan on: a caller can check the takt against every move's T_min before
    planning any front's points. Errors as :func:`energy_time_front`'s."""
    checks.instance(front, FrontOptions, "front", "pass FrontOptions(points=…, span=…, recheck=…)")
    start, goal, points = fastest.start, fastest.goal, front.points
    cold_options = dataclasses.replace(options, guess=None)
    rechecked = recheck_indices(points, front.recheck)
    durations = durations_of(fastest.duration_s, points, front.span)
    found: list[FrontPoint] = []
    previous, previous_energy = fastest, plan_energy_J(fastest, options)
    for i, T in enumerate(durations):
        found.append(_point(robot, start, goal, zone, mode, float(T), options, (previous, previous_energy),
                            i in rechecked, cold_options))
        previous, previous_energy = found[-1].plan, found[-1].energy_J
        if on_point is not None:
            on_point(i + 1, points)
    energies = np.array([p.energy_J for p in found])
    return Front(mode=mode, start=fastest.start, goal=fastest.goal, minimum_duration_s=fastest.duration_s,
                 points=tuple(found), knee_index=knee_index(durations, energies), time_optimal=fastest,
                 time_optimal_energy_J=plan_energy_J(fastest, options),
                 hold_power_W=hold_power_W(robot, fastest.goal, options),
                 energy_model=options.objective_options.energy_model)


def warm_options(options: PlanOptions, guess: Plan) -> PlanOptions:
    """``options`` for a solve warm-started from ``guess``: that guess, and :data:`WARM_IPOPT`
    under the options' own IPOPT settings (theirs win)."""
    solver = dataclasses.replace(options.solver, ipopt={**WARM_IPOPT, **options.solver.ipopt})
    return dataclasses.replace(options, guess=guess, solver=solver)


def held_guess(previous: Plan, duration_s: float) -> Plan:
    """``previous`` followed by a hold at its goal up to ``duration_s`` (s, ≥ its duration), as a
    guess Plan: a cubic B-spline fit (ends at rest) of as many spans as its motion; the NLP refits
    a guess to its own motion, so the fit need only be close."""
    motion = previous.motion
    control_points = motion.intervals + 3
    t = np.linspace(0.0, duration_s, 8 * control_points)
    q = motion.evaluate(np.minimum(t, motion.duration_s))[1]
    return dataclasses.replace(previous, motion=BSplineMotion.fit(t, q, duration_s, control_points, 3))


def _point(robot: Robot, start: np.ndarray, goal: np.ndarray, zone: Zone | None, mode: Mode, duration_s: float,
           options: PlanOptions, previous: tuple[Plan, float], recheck: bool, cold_options: PlanOptions) -> FrontPoint:
    """One point at ``duration_s``: warm from the ``previous`` (plan, energy) (cold once more if that
    fails), again from it held at the goal if the energy rose above it, and a cold re-check if
    asked; the lowest-energy plan kept."""
    def solve(guess_options: PlanOptions) -> Plan:
        return plan(robot, start, goal, zone, mode, "energy", duration_s=duration_s, options=guess_options)

    neighbour, neighbour_energy = previous
    started = time.process_time()
    warm: Plan | None
    try:
        warm = solve(warm_options(options, neighbour))
    except SolverError:
        warm = None
    cold = cold_cpu = cold_status = None
    if warm is None or recheck:
        cold_started = time.process_time()
        try:
            cold = solve(cold_options)
            cold_status = cold.solver_status
        except SolverError as exc:
            if warm is None:
                raise SolverError(f"the front's point at T = {duration_s:.4g} s failed warm and cold: {exc}",
                                  solver=exc.solver, status=exc.status, iterations=exc.iterations,
                                  violated=exc.violated) from exc
            cold_status = exc.status
        if warm is not None:
            cold_cpu = time.process_time() - cold_started
    warm_energy = None if warm is None else plan_energy_J(warm, options)
    cold_energy = None if cold is None else plan_energy_J(cold, options)
    held = held_energy = None
    if min(e for e in (warm_energy, cold_energy) if e is not None) > neighbour_energy:
        try:
            held = solve(warm_options(options, held_guess(neighbour, duration_s)))
            held_energy = plan_energy_J(held, options)
        except SolverError:
            pass  # the first solve's plan stands
    spent = time.process_time() - started - (cold_cpu or 0.0)
    candidates = [(energy, kept, kind) for energy, kept, kind in ((warm_energy, warm, "warm"),
                                                                (held_energy, held, "held"),
                                                                (cold_energy, cold, "cold"))
                  if energy is not None and kept is not None]
    energy, kept, kind = min(candidates, key=lambda c: c[0])  # on a tie the first (min keeps it)
    return FrontPoint(duration_s=kept.duration_s, energy_J=energy, plan=kept,
                      iterations=(warm or kept).iterations, warm=kind != "cold",
                      cold_energy_J=cold_energy if recheck else None, warm_energy_J=warm_energy,
                      cpu_time_s=spent, cold_cpu_time_s=cold_cpu if recheck else None,
                      cold_status=cold_status if recheck else None, held_energy_J=held_energy, held=kind == "held")

def cycle_front(fronts: list[Front], dwell_s: float) -> list[tuple[float, float]]:
    """The cycle's front: (cycle time Σ T_i + dwell in s, least Σ E_i(T_i) in J) at every vertex
    of the sum of the moves' fits, from every move at T_min to every move at its fit's last
    vertex. The sum of convex piecewise-linear fits minimized under Σ T_i = C is convex and
    piecewise linear, with vertices where the moves' segments, taken steepest first, end
    (:func:`zonetraj.cells.takt.split_takt` picks the point at one C); exact on the fits.
    Energies of the moves only: dwelling at the same points costs the same at any cycle time."""
    time_s = sum(f.minimum_duration_s for f in fronts) + check_dwell(dwell_s)
    energy = sum(f.time_optimal_energy_J for f in fronts)
    result = [(time_s, energy)]
    for _, length, slope in steepest_segments(fronts):
        time_s, energy = time_s + length, energy + slope * length
        result.append((time_s, energy))
    return result


def check_dwell(dwell_s: float) -> float:
    """``dwell_s`` as a number of s ≥ 0 (InputError otherwise)."""
    dwell = checks.real(dwell_s, "dwell_s")
    if dwell < 0:
        raise InputError(f"dwell_s = {dwell:g} must be ≥ 0 (s): the dwells' total time")
    return dwell


def steepest_segments(fronts: list[Front]) -> list[tuple[int, float, float]]:
    """Every segment of the moves' fits as (move index, length in s, slope in J/s), steepest
    first (ties by move, then by position in the fit, so the order is deterministic)."""
    segments = [(slope, i, k, float(length)) for i, front in enumerate(fronts)
                for k, (length, slope) in enumerate(zip(np.diff(front.hull[0]), front.slopes))]
    return [(i, length, float(slope)) for slope, i, k, length in sorted(segments)]
