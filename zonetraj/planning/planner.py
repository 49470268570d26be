"""``plan``: a rest-to-rest motion between two configurations, inside (or outside) the zone.

Modes (:mod:`zonetraj.planning.zone_modes`): ``inside`` keeps g(q) ≤ −margin at every check
point (and checks it on denser samples); ``free`` ignores the zone; ``outside`` pushes the
motion through the zone's complement; ``naive`` is the unoptimized baseline — the straight line
in joint space with the smooth rest-to-rest time law q(t) = q₀ + (q₁ − q₀)(3σ² − 2σ³), σ = t/T,
of the given duration (or, with a free final time, the shortest duration within the limits);
it is a cubic in t, so both motion representations hold it exactly. ``line`` is the strongest
simple baseline: the same straight path with its timing optimized for the objective at the same
duration (the B-spline's control points held on the segment; B-spline only), so a comparison can
split a saving into what the path buys and what the timing buys.
Objectives: :mod:`zonetraj.planning.objectives`. Transcriptions: the B-spline
(:mod:`zonetraj.planning._bspline_nlp`, the default) and Hermite–Simpson
(:mod:`zonetraj.planning._hermite_simpson_nlp`).

From the straight line the B-spline planner runs two starts and keeps the better
(:mod:`zonetraj.planning._bspline_starts`). A failed ``inside`` B-spline solve on an arm of 6
joints or more whose straight line leaves the zone is solved again from a path through the zone
(:mod:`zonetraj.planning.zone_path`). A B-spline solve that still fails, or whose motion fails a
check, is retried with Hermite–Simpson (not in mode ``line``); ``Plan.start_from`` says what ran.
On arms of 6 joints or more a plan from the straight line solves its NLP with the variables
scaled by the limits and IPOPT's gradient-based scaling off, an ``inside`` plan from a guess with
IPOPT's scaling off (``SolverOptions.scaling``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from zonetraj._core.periods import sample_times
from zonetraj.errors import InputError, SolverError
from zonetraj.model.energy import mechanical_energy_J
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning._arguments import Task, check_task
from zonetraj.planning._bspline_nlp import DEGREE
from zonetraj.planning._bspline_starts import STRAIGHT_LINE, solve_bspline, solve_exact
from zonetraj.planning._checks import at_limit, limit_excess, most_violated, violations
from zonetraj.planning._hermite_simpson_nlp import HermiteSimpsonNLP
from zonetraj.planning._nlp import FREE_TIME_BOUNDS_S, NLPProblem, NLPSolution, Structure
from zonetraj.planning.bspline import BSplineMotion
from zonetraj.planning.hermite_simpson import Knots
from zonetraj.planning.objectives import Objective
from zonetraj.planning.options import ZONE_MODES, Mode, ObjectiveName, PlanOptions, Representation, ScalingPart
from zonetraj.planning.result import Motion, Plan, TimeLaw
from zonetraj.planning.zone_modes import ZoneConstraint, inside_endpoints
from zonetraj.planning.zone_path import line_leaves_zone, waypoint_motion, zone_waypoints
from zonetraj.zones.zone import Zone

# Violations (fractions of each constraint's scale, see _checks) accepted at the collocation
# points, and over the whole motion: a law sampled from a plan is checked to 1e-6 of its limits
# (zonetraj.laws.checks.LIMIT_RTOL), so the plan keeps a tenth of that; IPOPT's own slips
# (bound_relax_factor, constr_viol_tol: 1e-8, _nlp.IPOPT_OPTIONS) are a tenth again.
POINT_TOLERANCE = 1e-6
DENSE_TOLERANCE = 1e-7
# The whole-motion limit check (_checks.limit_excess) samples this many points an interval
# (or dense_per_interval if more) and bounds τ's bulge between them: at 40 the bound exceeds
# the true peak by ~1e-5 of the limit, so the polish below tightens by little more than needed.
LIMIT_SAMPLES_PER_INTERVAL = 40
# The period (s) nlp_law samples a plan at by default: the plan is checked at the speed that law
# plays it at (slowed to whole periods), as well as at its own.
LAW_PERIOD_S = 1e-3
# The feasibility polish (_polish): re-solves, each warm-started from the last, with the effort,
# velocity or acceleration limit of every joint that exceeds its limit lowered by
# POLISH_SAFETY × its excess (the re-solve moves the peak by about the excess, not exactly).
POLISH_ROUNDS = 4
POLISH_SAFETY = 2.0
# Hermite–Simpson's intervals when none are given.
HERMITE_SIMPSON_INTERVALS = 50
# B-spline knot spans (K = 83 control points per joint) for every arm and duration: on rpr3
# pairs from 1.3 to 4 times the shortest straight-line duration they stayed within +1.1 % of
# Hermite–Simpson's energies where 40 spans lost up to 12 % (docs/planning.md, "The guard").
BSPLINE_INTERVALS = 80
# The straight line is checked on this many dense samples (Hermite–Simpson's 50 intervals × 10).
LINE_SAMPLES = 501


def straight_line_knots(start: np.ndarray, goal: np.ndarray, duration_s: float, intervals: int) -> Knots:
    """The straight line from start to goal (n,) with the cubic rest-to-rest time law, as Knots."""
    sigma = np.linspace(0.0, 1.0, 2 * intervals + 1)[:, None]
    delta = (goal - start)[None, :]
    q = start + delta * (3 * sigma**2 - 2 * sigma**3)
    qd = delta * (6 * sigma - 6 * sigma**2) / duration_s
    qdd = delta * (6 - 12 * sigma) / duration_s**2
    return Knots(duration_s=duration_s, q=q[::2], qd=qd[::2], qdd=qdd[::2], qdd_mid=qdd[1::2])


def straight_line(start: np.ndarray, goal: np.ndarray, duration_s: float, representation: Representation,
                  intervals: int) -> Motion:
    """The straight line with the cubic rest-to-rest time law in ``representation`` (exact in
    both: the law is a cubic in t)."""
    line = straight_line_knots(start, goal, duration_s, intervals)
    if representation == "hermite_simpson":
        return line
    t = np.linspace(0.0, duration_s, 4 * (intervals + DEGREE))
    q = line.evaluate(t)[1]
    q[0], q[-1] = start, goal  # the fit keeps its ends, exactly
    return BSplineMotion.fit(t, q, duration_s, intervals + DEGREE, DEGREE)


def _law_speeds(duration_s: float) -> tuple[float, ...]:
    """The speed factors a motion of ``duration_s`` is checked at: its own, and that of its law
    at LAW_PERIOD_S (:func:`zonetraj._core.periods.sample_times`)."""
    return 1.0, sample_times(duration_s, LAW_PERIOD_S)[1]


def _excess_by_joint(robot: Robot, limits: Limits, motion: Motion, per_interval: int) -> dict[str, np.ndarray]:
    """:func:`_checks.limit_excess` at the plan's limit-check density and its law's speeds."""
    return limit_excess(robot, motion, limits, max(per_interval, LIMIT_SAMPLES_PER_INTERVAL),
                        _law_speeds(motion.duration_s))


def shortest_naive_duration(robot: Robot, start: np.ndarray, goal: np.ndarray, limits: Limits,
                            samples: int = LINE_SAMPLES) -> float:
    """The shortest T (s) for which the straight line stays within the limits over the whole
    motion (``samples`` uniform samples and τ's bound between them, at its own speed and its law's;
    bisection to 0.1 %); SolverError when no T up to the free-time bound does."""
    slow, fast = FREE_TIME_BOUNDS_S[1], FREE_TIME_BOUNDS_S[0]

    def excess(T: float) -> float:
        line = straight_line_knots(start, goal, T, 1)
        return max(float(v.max()) for v in limit_excess(robot, line, limits, samples - 1, _law_speeds(T)).values())

    if excess(slow) > 0:
        raise SolverError(f"the straight line stays beyond the limits even at T = {slow:g} s (gravity alone "
                          "exceeds an effort limit): raise the effort limits or move the endpoints", violated="effort")
    while slow / fast > 1.001:
        middle = np.sqrt(slow * fast)
        slow, fast = (middle, fast) if excess(middle) <= 0 else (slow, middle)
    return float(slow)


def default_intervals(representation: Representation) -> int:
    """The intervals used when none are given: BSPLINE_INTERVALS knot spans for the B-spline,
    HERMITE_SIMPSON_INTERVALS for Hermite–Simpson."""
    return HERMITE_SIMPSON_INTERVALS if representation == "hermite_simpson" else BSPLINE_INTERVALS


@dataclass(frozen=True)
class _Build:
    """The build step's result: the task with its endpoints as planned (projected into the zone
    if asked), its zone constraint, the straight line, and the settings and notes the Plan records
    (the solve step adds to them when it falls back on Hermite–Simpson or polishes)."""

    task: Task
    constraint: ZoneConstraint | None
    intervals: int
    line: Motion
    settings: dict
    notes: list[str]


def plan(robot: Robot, start: np.ndarray, goal: np.ndarray, zone: Zone | None = None, mode: Mode = "inside",
         objective: ObjectiveName = "energy", *, duration_s: float | None = None,
         options: PlanOptions = PlanOptions()) -> Plan:
    """Plan a rest-to-rest motion of ``robot`` from ``start`` to ``goal`` (each (n,), rad or m).

    Three steps: the arguments are checked (:func:`zonetraj.planning._arguments.check_task`),
    the problem built (:func:`_build`: the zone constraint and the straight line; :func:`_problem`:
    the NLP), and solved and checked (:func:`_solve`; mode ``naive`` checks the straight line).

    Args:
        zone: the zone (:func:`zonetraj.zones.analyze`; needed for modes ``inside`` and ``outside``).
        mode: ``inside`` | ``free`` | ``outside`` | ``naive`` | ``line`` (module docstring).
        objective: ``energy`` | ``effort`` | ``time`` | ``time_energy`` (:mod:`zonetraj.planning.objectives`).
        duration_s: the final time T in s; None for a free final time (objectives ``time``,
            ``time_energy``, and ``naive``, which then takes the shortest feasible T).
        options: the limits, a warm start, the objective's, zone modes', transcription's and
            solver's options (:class:`~zonetraj.planning.options.PlanOptions`).

    Raises:
        InputError: an argument of the wrong type or shape (naming it: a path where a Zone is
            expected, a string for a number, …), bad configurations (wrong length, NaN, outside
            the joint box), options, or endpoints outside the zone in ``inside`` mode.
        SolverError: IPOPT did not converge, the result breaks a constraint beyond tolerance, or
            the naive motion breaks a limit; with IPOPT's ``status``, its ``iterations`` and the
            most ``violated`` constraint group (also in the message).
    """
    built = _build(check_task(robot, start, goal, zone, mode, objective, duration_s, options))
    return _naive(built) if mode == "naive" else _solve(built, _problem(built))


def _zone_constraint(task: Task, notes: list[str]) -> tuple[ZoneConstraint | None, Task]:
    """The zone constraint of the task's mode (None for free, naive and line) and the task with
    its endpoints projected into the zone if its options ask (each move told in ``notes``)."""
    zone = task.zone
    if task.mode not in ZONE_MODES or zone is None:  # check_task refused a zone mode without a zone
        return None, task
    options = task.options.zone_options
    if task.mode == "inside":
        start, goal = inside_endpoints(task.robot, zone, task.start, task.goal, options, notes)
        task = dataclasses.replace(task, start=start, goal=goal)
    return ZoneConstraint.of(zone, task.mode, options, task.start, task.goal), task


def _build(task: Task) -> _Build:
    """The build step: the zone constraint, the settings and the straight line (at T, or at the
    shortest T that keeps the limits)."""
    robot, options, objective = task.robot, task.options, task.objective
    representation = options.transcription.representation
    intervals = options.transcription.intervals or default_intervals(representation)
    notes: list[str] = []
    constraint, task = _zone_constraint(task, notes)
    zone_options = options.zone_options
    settings = {"intervals": intervals, "free_time": task.duration_s is None, "limits": task.limits.to_dict(),
                "zone_margin": zone_options.margin, "exit_fraction": zone_options.exit_fraction,
                "outside_penalty": zone_options.outside_penalty,
                "effort_weights": objective.effort_weights.tolist(), "energy_weight": objective.energy_weight,
                "regularization": objective.regularization, "representation": representation,
                "transcription": _TRANSCRIPTIONS[representation]}
    naive_T = task.duration_s or shortest_naive_duration(robot, task.start, task.goal, task.limits)
    line = straight_line(task.start, task.goal, naive_T, representation, intervals)
    return _Build(task, constraint, intervals, line, settings, notes)


def _scaling(task: Task) -> tuple[tuple[ScalingPart, ...], dict]:
    """The NLP's scaled parts and the IPOPT options that go with them (``SolverOptions.scaling``):
    the solver's own, or by the rule on an arm of ``scaled_joints`` joints or more, variables
    scaled and IPOPT's gradient-based scaling off for a plan from the straight line, IPOPT's
    scaling off alone for an ``inside`` plan from a guess, and nothing for the rest."""
    solver = task.options.solver
    if solver.scaling is not None:
        return solver.scaling, {}
    if solver.scaled_joints is None or task.robot.n < solver.scaled_joints:
        return (), {}
    if task.options.guess is None:
        return ("variables",), {"nlp_scaling_method": "none"}
    return (), {"nlp_scaling_method": "none"} if task.mode == "inside" else {}


def _problem(built: _Build) -> NLPProblem:
    """The NLP of the built task, from the guess plan's motion or the straight line."""
    task, solver, guess = built.task, built.task.options.solver, built.task.options.guess
    scaling, scaling_ipopt = _scaling(task)
    return NLPProblem(robot=task.robot, start=task.start, goal=task.goal, intervals=built.intervals,
                      duration_s=task.duration_s, limits=_nlp_limits(task.robot, task.limits),
                      objective=task.objective, zone_constraint=built.constraint,
                      guess=guess.motion if guess is not None else built.line,
                      ipopt_options={"max_iter": int(solver.max_iterations),
                                     "max_cpu_time": float(solver.max_cpu_time_s), **scaling_ipopt, **solver.ipopt},
                      on_line=task.mode == "line", scaling=scaling)


def _naive(built: _Build) -> Plan:
    """Mode ``naive``: the straight line, not optimized, checked as a plan."""
    line = built.line
    tau = built.task.robot.dynamics.inverse(*_law_points(line), friction="smooth")  # as the points are checked
    naive = NLPSolution(motion=line, tau=tau, objective=np.nan, status="not optimized",
                        success=True, iterations=0, wall_time_s=0.0, compiled=False)
    return _finish(built, naive, "the straight line, not optimized")


def _solve(built: _Build, problem: NLPProblem) -> Plan:
    """The solve step: ``problem`` solved (the B-spline from its starts, or Hermite–Simpson), the
    motion polished to keep the limits between its check points, checked, and packaged; a
    B-spline that fails or fails its check is solved again with Hermite–Simpson (module docstring)."""
    task = built.task
    started_from = "a guess plan" if task.options.guess is not None else STRAIGHT_LINE
    spent: NLPSolution | None = None  # a failed B-spline's solves, counted into the fallback's
    if task.options.transcription.representation == "bspline":
        solution, start_from = solve_bspline(problem, started_from, task.options.solver.starts)
        if not solution.success and solution.status not in TIME_CAPPED:
            solution, start_from = _through_zone(built, problem, solution, start_from)
        # Hermite–Simpson cannot hold the path on the segment (mode line); a solve stopped by
        # the time cap would only spend another cap.
        if task.mode == "line" or solution.status in TIME_CAPPED:
            if not solution.success:
                _raise_failure(built, solution)
            return _finish(built, _polish(built, problem, solution, solve_exact), start_from)
        if solution.success:
            solution = _polish(built, problem, solution, solve_exact)
            try:
                return _finish(built, solution, start_from)
            except SolverError as exc:  # a check between the B-spline's check points: finer points may pass
                failure = f"failed its check ({exc.violated})"
        else:
            failure = f"failed ({solution.status})"
        built.settings.update(representation="hermite_simpson", transcription=_TRANSCRIPTIONS["hermite_simpson"])
        built.notes.append(f"the B-spline solve {failure}; solved with Hermite–Simpson (N = {problem.intervals}) "
                           "instead")
        started_from = f"{started_from} with Hermite–Simpson, after the B-spline {failure}"
        spent = solution
    solution = _solve_hermite_simpson(problem)
    if not solution.success:
        _raise_failure(built, solution)
    if spent is not None:
        solution = dataclasses.replace(solution, iterations=spent.iterations + solution.iterations,
                                       wall_time_s=spent.wall_time_s + solution.wall_time_s)
    return _finish(built, _polish(built, problem, solution, _solve_hermite_simpson), started_from)


def _through_zone(built: _Build, problem: NLPProblem, failed: NLPSolution, start_from: str
                  ) -> tuple[NLPSolution, str]:
    """After a ``failed`` inside B-spline solve on an arm of ``path_retry_joints`` joints or
    more whose straight line leaves the zone: the B-spline solved again from a path through the
    zone (:mod:`zonetraj.planning.zone_path`), the iterations and IPOPT time of both counted; else,
    or when no roadmap path joins the endpoints (noted), ``failed`` as it is."""
    task = built.task
    joints, margin = task.options.zone_options.path_retry_joints, task.options.zone_options.margin
    if (task.mode != "inside" or task.zone is None or joints is None or task.robot.n < joints
            or not line_leaves_zone(task.zone, task.start, task.goal, margin)):
        return failed, start_from
    waypoints = zone_waypoints(task.robot, task.zone, task.start, task.goal, margin)
    if waypoints is None:
        built.notes.append(f"the B-spline solve failed ({failed.status}) and no roadmap path through the zone joins "
                           "the endpoints")
        return failed, start_from
    path = waypoint_motion(waypoints, problem.guess.duration_s, problem.intervals + DEGREE, DEGREE)
    retry = solve_exact(dataclasses.replace(problem, guess=path))
    retry = dataclasses.replace(retry, iterations=failed.iterations + retry.iterations,
                                wall_time_s=failed.wall_time_s + retry.wall_time_s)
    built.notes.append(f"the B-spline solve from {start_from} failed ({failed.status}); solved again from a path "
                       f"through the zone ({len(waypoints)} waypoints)")
    if not retry.success:
        return retry, start_from
    return retry, f"a path through the zone ({len(waypoints)} waypoints), after the solve from {start_from} failed"


def _solve_hermite_simpson(problem: NLPProblem) -> NLPSolution:
    return HermiteSimpsonNLP.of(Structure.of(problem), problem.intervals, problem.ipopt_options).solve(problem)


def _polish(built: _Build, problem: NLPProblem, solution: NLPSolution,
            solve: Callable[[NLPProblem], NLPSolution]) -> NLPSolution:
    """A successful ``solution`` of ``problem`` whose motion keeps the task's limits over its whole
    length (:func:`_excess_by_joint`, within DENSE_TOLERANCE); when the rounds run out or a
    re-solve fails, the last successful solution, which then fails the plan's check.

    The NLP bounds τ at its check points only, and τ(q(t)) bulges between them (by 4.5e-4 of
    q1's limit on README's example, an energy optimum riding its effort limit). Up to POLISH_ROUNDS times,
    the limits of each joint and kind that exceed theirs are lowered in the NLP by POLISH_SAFETY
    times the excess and the problem solved again by ``solve`` from the last motion; the
    iterations and IPOPT time of every solve are summed into the result; the notes say how many."""
    robot, limits, notes = built.task.robot, built.task.limits, built.notes
    per_interval = built.task.options.transcription.dense_per_interval
    nlp_limits, rounds, kept = problem.limits, 0, solution
    while True:
        excess = _excess_by_joint(robot, limits, kept.motion, per_interval)
        over = {kind: np.where(amount > DENSE_TOLERANCE, amount, 0.0) for kind, amount in excess.items()}
        if not any(amount.any() for amount in over.values()) or rounds == POLISH_ROUNDS:
            break
        nlp_limits = dataclasses.replace(nlp_limits, **{
            kind: getattr(nlp_limits, kind) - POLISH_SAFETY * amount * np.where(amount > 0, getattr(limits, kind), 0.0)
            for kind, amount in over.items()})
        problem = dataclasses.replace(problem, limits=nlp_limits, guess=kept.motion)
        rounds += 1
        polished = solve(problem)
        polished = dataclasses.replace(polished, iterations=kept.iterations + polished.iterations,
                                       wall_time_s=kept.wall_time_s + polished.wall_time_s)
        if not polished.success:  # the last motion stays, to fail its check (or pass it at finer points)
            kept = dataclasses.replace(kept, iterations=polished.iterations, wall_time_s=polished.wall_time_s)
            notes.append(f"polish re-solve {rounds} failed ({polished.status})")
            break
        kept = polished
    if rounds:
        notes.append(f"{rounds} polish re-solve(s), the NLP's limits lowered where the motion exceeded them between "
                     "its check points")
    return kept


_TRANSCRIPTIONS = {
    "bspline": "clamped cubic B-spline, control points as variables, tau variables at the check points",
    "hermite_simpson": "Hermite-Simpson collocation, piecewise-quadratic qdd integrated exactly (C2)",
}


def _nlp_limits(robot: Robot, limits: Limits) -> Limits:
    """The limits the NLP enforces: each effort limit lowered by the joint's friction loss F, the
    most the exact friction F·sgn(q̇) can exceed the NLP's smoothed F·tanh(q̇/v_s) (near rest,
    where energy-optimal motions put their largest efforts), so the exact efforts keep the limits."""
    friction = robot.dynamics.frictionloss
    if not friction.any():
        return limits
    stuck = [f"{name} ({limit:g} ≤ {f:g})" for name, limit, f in zip(robot.joint_names, limits.effort, friction)
             if limit <= f]
    if stuck:
        raise InputError(f"effort limits do not exceed the friction loss of {', '.join(stuck)}: those joints "
                         "cannot move; raise their effort limits")
    return dataclasses.replace(limits, effort=limits.effort - friction)


TIME_CAPPED = ("Maximum_CpuTime_Exceeded", "Maximum_WallTime_Exceeded")  # the second: an explicit ipopt cap
# What to change after IPOPT's return_status, by its cause.
_ADVICE = {
    "Infeasible_Problem_Detected": "no motion keeps every constraint: relax the limits at their bounds, lengthen the "
                                   "duration or choose other endpoints",
    "Maximum_Iterations_Exceeded": "IPOPT ran out of iterations: raise them (--max-iterations N on the command "
                                   "line; solver=SolverOptions(max_iterations=N) in Python, in PlanOptions for "
                                   "plan()), or change the duration or the endpoints",
    **dict.fromkeys(TIME_CAPPED, "the solve hit its time cap: raise it (--max-cpu-time S on the command line; "
                                 "solver=SolverOptions(max_cpu_time_s=S) in Python, in PlanOptions for plan()), "
                                 "use fewer intervals, or change the duration or the endpoints"),
    "Restoration_Failed": "IPOPT could not get back to feasible points: relax the limits at their bounds, lengthen "
                          "the duration or choose other endpoints",
    "Invalid_Number_Detected": "the dynamics or limits gave NaN or inf: check the model's numbers and the limits",
    "Diverging_Iterates": "the iterates grew without bound: give finite limits or a fixed duration",
    "User_Requested_Stop": "the solve was stopped: run it again",
}
_NUMERICAL_ADVICE = ("IPOPT stalled numerically: change the duration or the endpoints, or try the other "
                     "representation (--representation)")


def failure_advice(status: str) -> str:
    """What to change after an IPOPT solve that ended with ``status`` (its return_status)."""
    return _ADVICE.get(status, _NUMERICAL_ADVICE)


def _raise_failure(built: _Build, solution: NLPSolution) -> None:
    """SolverError for a failed solve: IPOPT's status, iterations, the most violated group at
    the NLP's own points and the limits that are active there."""
    robot, limits = built.task.robot, built.task.limits
    q, qd, qdd = _law_points(solution.motion)
    groups = violations(robot, limits, solution.motion.law_fractions(), q, qd, qdd, solution.tau, built.constraint,
                        built.task.start, built.task.goal, friction="smooth")
    groups["continuity"] = solution.motion.continuity()
    group, amount = most_violated(groups)
    active = at_limit(robot, limits, qd, qdd, solution.tau)
    raise SolverError(f"IPOPT failed ({solution.status}) after {solution.iterations} iterations; most violated "
                      f"constraint group: {group} ({amount:.3g}); at their limits: {', '.join(active) or 'none'}; "
                      f"{failure_advice(solution.status)}",
                      solver="ipopt", status=solution.status, iterations=solution.iterations, violated=group)


def _law_points(motion: Motion) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, q̇, q̈) at the NLP's own points (``motion.law_fractions()``), each (P, n)."""
    return motion.evaluate(motion.law_fractions() * motion.duration_s)[1:]


def objective_value(robot: Robot, objective: Objective, motion: Motion) -> float:
    """The objective of ``motion`` on its NLP's check points (``motion.quadrature()``), τ from
    inverse dynamics."""
    fractions, weights = motion.quadrature()
    _, q, qd, qdd = motion.evaluate(fractions * motion.duration_s)
    return objective.value(motion.duration_s, robot.dynamics.inverse(q, qd, qdd), qd, weights)


def _finish(built: _Build, solution: NLPSolution, start_from: str) -> Plan:
    """Check the motion at its points and densely, and package it as a Plan (or raise SolverError)."""
    task, constraint = built.task, built.constraint
    robot, mode, objective, limits = task.robot, task.mode, task.objective, task.limits
    start, goal = task.start, task.goal
    per_interval = task.options.transcription.dense_per_interval
    motion, tau, status, iterations = solution.motion, solution.tau, solution.status, solution.iterations
    fractions = motion.law_fractions()
    q, qd, qdd = _law_points(motion)
    # The points hold the NLP's τ, made with its smoothed friction; the dense samples, every
    # reported effort and the energy use the exact (Coulomb) friction.
    groups = violations(robot, limits, fractions, q, qd, qdd, tau, constraint, start, goal, friction="smooth")
    groups["continuity"] = motion.continuity()
    t, dq, dqd, dqdd = motion.sample(per_interval)
    dtau = robot.dynamics.inverse(dq, dqd, dqdd)
    dense_groups = violations(robot, limits, t / motion.duration_s, dq, dqd, dqdd, dtau, constraint, start, goal)
    # The limits over the whole motion, at the plan's speed and its law's, not only on its samples.
    dense_groups.update({kind: max(0.0, float(amount.max()))
                         for kind, amount in _excess_by_joint(robot, limits, motion, per_interval).items()})
    # The dense check of a hard zone bound is strict: g ≤ 0 without the margin.
    if constraint is not None and constraint.hard:
        strict = dataclasses.replace(constraint, options=dataclasses.replace(constraint.options, margin=0.0))
        dense_groups["zone"] = float(strict.violation(t / motion.duration_s, dq).max())
    for label, checked, tolerance in (("NLP's points", groups, POINT_TOLERANCE),
                                      ("dense samples", dense_groups, DENSE_TOLERANCE)):
        for group, amount in checked.items():
            allowed = POINT_TOLERANCE if group == "zone" else tolerance
            if amount > allowed:
                what = "the naive straight line" if mode == "naive" else f"the {mode} plan ({status})"
                fix = ("lengthen the duration" if mode == "naive"
                       else "raise intervals or the zone margin, or relax the limits")
                raise SolverError(f"{what} violates {group} by {amount:.3g} at the {label} "
                                  f"(tolerance {allowed:g}): {fix}", solver=None if mode == "naive" else "ipopt",
                                  status=status, iterations=iterations, violated=group)
    order = np.argsort(fractions, kind="stable")
    law = TimeLaw(t=fractions[order] * motion.duration_s, q=q[order], qd=qd[order], qdd=qdd[order], tau=tau[order])
    energy = mechanical_energy_J(t, dtau, dqd)
    return Plan(robot_name=robot.name, model_hash=robot.model_hash, joint_names=robot.joint_names, mode=mode,
                objective=objective.name, start=start, goal=goal, motion=motion,
                representation="bspline" if isinstance(motion, BSplineMotion) else "hermite_simpson",
                start_from=start_from, time_law=law,
                dense=TimeLaw(t=t, q=dq, qd=dqd, qdd=dqdd, tau=dtau), dense_per_interval=per_interval,
                objective_value=objective_value(robot, objective, motion), energy_J=energy, solver_status=status,
                iterations=iterations, wall_time_s=solution.wall_time_s, max_violation=max(groups.values()),
                violations=groups, dense_violations=dense_groups,
                zone_time_fraction=None if task.zone is None else float(np.mean(task.zone.contains(dq))),
                settings=built.settings, notes=built.notes)
